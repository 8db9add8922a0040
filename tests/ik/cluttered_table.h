#pragma once
// The Franka (franka_panda_curobo, fingers locked, end link panda_hand) with
// its cuRobo spheres on a cluttered table: the table-top scene of
// bench/bench_plan_franka.cc (robot base at the origin, a table in front,
// boxes, a bottle, a can, a shelf board, a side wall, a pole). Shared by
// tests/ik/ik_collision_test.cc and bench/bench_ik.cc.

#include <Eigen/Geometry>
#include <string>

#include "absl/status/statusor.h"
#include "engine/collision/exact_checker.h"
#include "engine/kinematics/robot.h"

namespace automoma::testing {

inline Eigen::Isometry3d TableAt(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

inline collision::CollisionWorld ClutteredTable() {
  collision::CollisionWorld w;
  w.AddBox("floor", {3.0, 3.0, 0.05}, TableAt(0.0, 0.0, -0.425));
  w.AddBox("pedestal", {0.3, 0.3, 0.39}, TableAt(0.0, 0.0, -0.205));
  w.AddBox("table_top", {0.7, 1.2, 0.04}, TableAt(0.7, 0.0, 0.18));
  for (const double x : {0.4, 1.0}) {
    for (const double y : {-0.55, 0.55})
      w.AddCylinder("table_leg", 0.03, 0.56, TableAt(x, y, -0.12));
  }
  w.AddBox("box_tall", {0.1, 0.1, 0.25}, TableAt(0.5, 0.2, 0.325));
  w.AddBox("box_flat", {0.15, 0.1, 0.12}, TableAt(0.6, -0.25, 0.26));
  w.AddBox("box_wide", {0.2, 0.2, 0.1}, TableAt(0.85, -0.05, 0.25));
  w.AddCylinder("bottle", 0.04, 0.3, TableAt(0.45, -0.05, 0.35));
  w.AddCylinder("can", 0.05, 0.2, TableAt(0.75, 0.35, 0.3));
  w.AddBox("shelf_board", {0.45, 0.8, 0.02}, TableAt(0.75, 0.0, 0.75));
  w.AddBox("side_wall", {0.6, 0.02, 0.9}, TableAt(0.7, -0.62, 0.65));
  w.AddCylinder("pole", 0.04, 1.2, TableAt(0.1, 0.6, 0.2));
  w.AddBox("crate", {0.3, 0.3, 0.5}, TableAt(-0.45, -0.45, -0.15));
  return w;
}
/// ESDF box of the scene (m).
inline Eigen::Vector3d ClutteredTableMin() { return {-1.1, -1.1, -0.5}; }
inline Eigen::Vector3d ClutteredTableMax() { return {1.3, 1.1, 1.3}; }

/// The Franka assembled from `assets` (the shared asset folder).
inline absl::StatusOr<RobotDescription> AssembleFranka(const std::string& assets) {
  RobotConfig cfg;
  cfg.source = "cluttered_table";
  cfg.urdf = assets + "/franka_panda_curobo/franka_panda.urdf";
  cfg.urdf_options.load_visuals = false;
  cfg.end_effector_link = "panda_hand";
  cfg.curobo_yaml = assets + "/franka_panda_curobo/franka_curobo_v2.yml";
  cfg.curobo_lock_joints = true;  // panda_finger_joint1/2 at 0.04 m
  return AssembleRobot(cfg);
}

}  // namespace automoma::testing
