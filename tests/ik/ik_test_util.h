#pragma once
// Helpers for the IK tests: the Franka Panda from the shared assets (fingers
// locked) with an independent orocos KDL forward kinematics built from the
// same URDF text by tests/kinematics/kdl_reference (urdfdom → KDL, no engine
// code), random configurations, and pose errors.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <kdl/treefksolverpos_recursive.hpp>
#include <map>
#include <memory>
#include <numbers>
#include <random>
#include <sstream>
#include <string>

#include "engine/kinematics/model.h"
#include "engine/kinematics/urdf_loader.h"
#include "engine/vkc/so3.h"
#include "tests/common/assets.h"
#include "tests/common/random_configuration.h"
#include "tests/kinematics/kdl_reference.h"

namespace automoma::testing {

inline Eigen::Isometry3d FromKdlFrame(const KDL::Frame& F) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = F.M(r, c);
    X.translation()[r] = F.p[r];
  }
  return X;
}

/// The Panda (franka_panda_curobo), fingers locked at 0.04 m, end link
/// panda_hand, and its KDL twin.
struct Franka {
  Model model;
  int hand = -1;
  KdlReference kdl;
  std::unique_ptr<KDL::TreeFkSolverPos_recursive> kdl_fk;

  /// World pose of `link` at q by KDL (independent of engine/kinematics).
  Eigen::Isometry3d KdlPose(const Eigen::VectorXd& q,
                            const std::string& link = "panda_hand") const {
    std::map<std::string, double> values = {{"panda_finger_joint1", 0.04},
                                            {"panda_finger_joint2", 0.04}};
    for (int d = 0; d < model.num_dofs; ++d) values[model.dof_names[d]] = q[d];
    KDL::Frame F;
    kdl_fk->JntToCart(KdlJointArray(kdl, values), F, link);
    return FromKdlFrame(F);
  }
};

inline std::string FrankaUrdf() { return SharedAsset("franka_panda_curobo/franka_panda.urdf"); }

/// Loads the Franka; false (with a message) when the assets are absent.
inline bool LoadFranka(Franka& out, std::string& why) {
  const std::string path = FrankaUrdf();
  if (!std::filesystem::exists(path)) {
    why = path + " does not exist";
    return false;
  }
  UrdfLoadOptions load;
  load.load_visuals = false;  // the asset ships collision meshes only
  auto tree = LoadUrdfFile(path, load);
  if (!tree.ok()) {
    why = std::string(tree.status().message());
    return false;
  }
  CompileOptions options;
  options.locked_joints = {{"panda_finger_joint1", 0.04}, {"panda_finger_joint2", 0.04}};
  auto model = CompileModel(*tree, options);
  if (!model.ok()) {
    why = std::string(model.status().message());
    return false;
  }
  out.model = *std::move(model);
  out.hand = out.model.LinkIndex("panda_hand");
  std::string error;
  if (!BuildKdlReference(FileText(path), out.kdl, error)) {
    why = error;
    return false;
  }
  out.kdl_fk = std::make_unique<KDL::TreeFkSolverPos_recursive>(out.kdl.tree);
  return true;
}

/// Uniform in the limits; unbounded DoFs, revolute or prismatic (the
/// virtual base), in [−π, π] (tests/common/random_configuration.h).
inline Eigen::VectorXd RandomConfiguration(const Model& model, std::mt19937& rng) {
  return RandomConfiguration(
      model, rng,
      UnboundedDofRange{.prismatic_lo = -std::numbers::pi, .prismatic_hi = std::numbers::pi});
}

/// Uniform random rotation (normalized Gaussian quaternion).
inline Eigen::Matrix3d RandomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  q.normalize();
  return q.toRotationMatrix();
}

inline Eigen::Vector3d RandomUnitVector(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
}

inline double PositionError(const Eigen::Isometry3d& X, const Eigen::Isometry3d& target) {
  return (X.translation() - target.translation()).norm();
}

inline double RotationError(const Eigen::Isometry3d& X, const Eigen::Isometry3d& target) {
  return so3::Log(target.linear().transpose() * X.linear()).norm();
}

/// Angle between axis k of two frames.
inline double AxisError(const Eigen::Isometry3d& X, const Eigen::Isometry3d& target, int k) {
  return std::acos(std::clamp(X.linear().col(k).dot(target.linear().col(k)), -1.0, 1.0));
}

inline bool WithinLimits(const Model& model, const Eigen::VectorXd& q) {
  for (int d = 0; d < model.num_dofs; ++d) {
    if (!(q[d] >= model.lower[d] && q[d] <= model.upper[d])) return false;
  }
  return true;
}

}  // namespace automoma::testing

#define LOAD_FRANKA_OR_SKIP(franka)                                           \
  SKIP_WITHOUT_SHARED_ASSETS();                                               \
  {                                                                           \
    std::string why_;                                                         \
    if (!::automoma::testing::LoadFranka(franka, why_)) GTEST_SKIP() << why_; \
  }
