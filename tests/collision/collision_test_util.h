#pragma once
// Shared helpers of the collision tests: robots (the project's summit_franka,
// the shared cuRobo Franka), a cluttered test scene, random configurations.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>

#include "engine/collision/exact_checker.h"
#include "engine/collision/self_collision.h"
#include "engine/collision/sphere_model.h"
#include "engine/kinematics/model.h"
#include "engine/kinematics/robot.h"
#include "engine/kinematics/urdf_loader.h"
#include "tests/common/assets.h"
#include "tests/common/random_configuration.h"

namespace automoma::collision::testing {

/// Covering-sphere fits (fast, contain the geometry).
inline SphereModelOptions Covering() {
  SphereModelOptions o;
  o.fitter = SphereFitter::kCovering;
  return o;
}
/// Options without fitting (config spheres only).
inline SphereModelOptions NoFit() {
  SphereModelOptions o;
  o.fit_missing = false;
  return o;
}
inline SphereModelOptions ExcludeLinks(std::vector<std::string> links) {
  SphereModelOptions o = Covering();
  o.exclude_links = std::move(links);
  return o;
}
/// Self-collision options with `samples` always-colliding samples.
inline SelfCollisionOptions WithSamples(int samples) {
  SelfCollisionOptions o;
  o.always_colliding.num_samples = samples;
  return o;
}

inline std::string FrankaYaml() {
  return ::automoma::testing::SharedAsset("franka_panda_curobo/franka_curobo_v2.yml");
}
inline std::string FrankaUrdf() {
  return ::automoma::testing::SharedAsset("franka_panda_curobo/franka_panda.urdf");
}
inline std::string SummitFrankaYaml() {
  return ::automoma::testing::ProjectFile("configs/robots/summit_franka.yaml");
}

/// Uniform within limits; unbounded revolute in [-π, π], unbounded prismatic
/// in [lo_inf, hi_inf] (tests/common/random_configuration.h).
inline Eigen::VectorXd RandomConfiguration(const Model& model, std::mt19937_64& rng,
                                           double lo_inf = -1.0, double hi_inf = 1.0) {
  return ::automoma::testing::RandomConfiguration(model, rng,
                                                  {.prismatic_lo = lo_inf, .prismatic_hi = hi_inf});
}

inline Eigen::Isometry3d Translation(double x, double y, double z, double yaw = 0.0) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

/// A kitchen-like cluttered scene around the origin (no floor): counters,
/// a table, a shelf with thin boards, poles, a tilted box, a ball.
inline CollisionWorld ClutteredWorld() {
  CollisionWorld w;
  w.AddBox("counter_north", {2.4, 0.6, 0.9}, Translation(0.0, 1.9, 0.45));
  w.AddBox("counter_east", {0.6, 1.6, 0.9}, Translation(1.9, 0.3, 0.45));
  w.AddBox("table_top", {0.9, 0.7, 0.04}, Translation(-1.2, -0.9, 0.74));
  w.AddCylinder("table_leg", 0.04, 0.72, Translation(-1.2, -0.9, 0.36));
  w.AddBox("shelf_board_low", {0.8, 0.35, 0.02}, Translation(1.3, -1.7, 0.5));
  w.AddBox("shelf_board_high", {0.8, 0.35, 0.02}, Translation(1.3, -1.7, 1.1));
  w.AddBox("shelf_side", {0.02, 0.35, 1.4}, Translation(0.89, -1.7, 0.7));
  w.AddCylinder("pole_a", 0.05, 2.0, Translation(0.6, 0.6, 1.0));
  w.AddCylinder("pole_b", 0.08, 1.2, Translation(-0.7, 0.9, 0.6));
  Eigen::Isometry3d tilted = Translation(-1.6, 0.6, 1.2, 0.5);
  tilted.rotate(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX()));
  w.AddBox("tilted_cabinet", {0.5, 0.4, 0.6}, tilted);
  w.AddSphere("lamp", 0.15, Translation(0.2, -0.8, 1.5));
  w.AddBox("wall_cabinet", {1.2, 0.35, 0.7}, Translation(0.0, 2.0, 1.75));
  return w;
}

}  // namespace automoma::collision::testing
