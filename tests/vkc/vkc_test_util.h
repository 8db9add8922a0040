#pragma once
// Test helpers for the VKC tests: an independent forward kinematics over a
// KinematicTree (a plain recursive walk, no compiled Model), a synthetic
// multi-joint object, and a "floating" 6-DoF robot (virtual base x, y, yaw +
// prismatic z, roll, pitch) whose TCP reaches any pose in closed form — the
// IK-free configuration of the inversion tests.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <string>

#include "engine/kinematics/kinematic_tree.h"

namespace automoma::testing {

inline Eigen::Isometry3d Motion(const JointDescription& j, double q) {
  Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
  if (j.type == JointType::kRevolute || j.type == JointType::kContinuous) {
    M.linear() = Eigen::AngleAxisd(q, j.axis.normalized()).toRotationMatrix();
  } else if (j.type == JointType::kPrismatic) {
    M.translation() = q * j.axis.normalized();
  }
  return M;
}

/// World pose of every link: X_WC = X_WP · X_PJ · M(axis, q), q from `values`
/// (missing = 0; mimic joints from their source). Independent of CompileModel.
inline std::map<std::string, Eigen::Isometry3d> TreeFk(
    const KinematicTree& tree, const Eigen::Isometry3d& X_W_root,
    const std::map<std::string, double>& values) {
  std::map<std::string, Eigen::Isometry3d> X_W;
  X_W[tree.root_link] = X_W_root;
  auto value = [&](const JointDescription& j) {
    if (j.mimic.has_value()) {
      auto it = values.find(j.mimic->joint);
      return j.mimic->multiplier * (it == values.end() ? 0.0 : it->second) + j.mimic->offset;
    }
    auto it = values.find(j.name);
    return it == values.end() ? 0.0 : it->second;
  };
  // Repeated sweeps: no reliance on the joint order of the tree.
  for (size_t pass = 0; pass <= tree.joints.size(); ++pass) {
    bool progress = false;
    for (const JointDescription& j : tree.joints) {
      if (X_W.contains(j.child_link) || !X_W.contains(j.parent_link)) continue;
      X_W[j.child_link] = X_W[j.parent_link] * j.X_PJ * Motion(j, value(j));
      progress = true;
    }
    if (!progress) break;
  }
  return X_W;
}

inline Eigen::Isometry3d Pose(const Eigen::Vector3d& p, const Eigen::Vector3d& rpy) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  X.translation() = p;
  return X;
}

inline Eigen::Isometry3d RandomPose(std::mt19937& rng, double max_translation = 1.0) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Quaterniond q(u(rng), u(rng), u(rng), u(rng));
  q.normalize();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = q.toRotationMatrix();
  X.translation() = max_translation * Eigen::Vector3d(u(rng), u(rng), u(rng));
  return X;
}

/// Max |entry| of the difference of two poses' 4×4 matrices.
inline double PoseError(const Eigen::Isometry3d& A, const Eigen::Isometry3d& B) {
  return (A.matrix() - B.matrix()).cwiseAbs().maxCoeff();
}

inline JointDescription MakeJoint(const std::string& name, JointType type,
                                  const std::string& parent, const std::string& child,
                                  const Eigen::Isometry3d& X_PJ,
                                  const Eigen::Vector3d& axis = Eigen::Vector3d::UnitZ(),
                                  double lower = -1.0, double upper = 1.0) {
  JointDescription j;
  j.name = name;
  j.type = type;
  j.parent_link = parent;
  j.child_link = child;
  j.X_PJ = X_PJ;
  j.axis = axis.normalized();
  if (type != JointType::kFixed) j.limits = JointLimits{lower, upper, 1.0, 10.0};
  return j;
}

inline LinkDescription MakeLink(const std::string& name,
                                const Eigen::Isometry3d& X_LG = Eigen::Isometry3d::Identity()) {
  LinkDescription l;
  l.name = name;
  GeometryInstance box;
  box.name = name + "_box";
  box.X_LG = X_LG;
  box.geometry.kind = Geometry::Kind::kBox;
  box.geometry.box_size = Eigen::Vector3d(0.1, 0.2, 0.3);
  l.collisions.push_back(box);
  GeometryInstance vis = box;
  vis.name = name + "_visual";
  vis.X_LG = X_LG * Pose({0.01, -0.02, 0.03}, {0.1, 0.2, 0.3});
  l.visuals.push_back(vis);
  Inertial inertial;
  inertial.X_LI = X_LG * Pose({-0.03, 0.02, 0.01}, {0.3, -0.2, 0.1});
  inertial.mass = 1.0;
  inertial.inertia = Eigen::Matrix3d::Identity() * 0.01;
  l.inertial = inertial;
  return l;
}

/// A synthetic cabinet with every case the inversion must handle: a door
/// whose path has a fixed anchor with rotated origin, a prismatic shift that
/// mimics the hinge, a revolute hinge with an oblique axis, a fixed handle; a
/// branch off a middle path link (a "latch"), a branch off the door (a
/// "knob"), and a drawer off the body. Geometry with non-identity origins
/// and inertials everywhere.
inline KinematicTree MakeTestCabinet() {
  KinematicTree t;
  t.name = "test_cabinet";
  t.root_link = "body";
  for (const char* name :
       {"body", "anchor", "slider", "door", "handle", "latch", "knob", "drawer", "drawer_handle"}) {
    t.links.push_back(MakeLink(name, Pose({0.05, 0.1, -0.02}, {0.2, -0.1, 0.4})));
  }
  t.joints.push_back(MakeJoint("anchor_fixed", JointType::kFixed, "body", "anchor",
                               Pose({0.3, 0.35, -0.1}, {0.1, 0.0, 0.5})));
  JointDescription shift =
      MakeJoint("door_shift", JointType::kPrismatic, "anchor", "slider",
                Pose({0.01, 0.02, 0.0}, {0.0, 0.2, 0.0}), {0, 1, 0}, -0.02, 0.0);
  shift.mimic = Mimic{"door_hinge", -0.009554, 0.001};
  t.joints.push_back(shift);
  t.joints.push_back(MakeJoint("door_hinge", JointType::kRevolute, "slider", "door",
                               Pose({0.0, 0.0, 0.02}, {0.0, 0.0, -0.3}), {0.1, 0.2, 1.0}, -0.5,
                               1.6));
  t.joints.push_back(MakeJoint("handle_fixed", JointType::kFixed, "door", "handle",
                               Pose({0.02, -0.33, 0.1}, {1.57, 0.0, 0.1})));
  t.joints.push_back(MakeJoint("latch_joint", JointType::kRevolute, "anchor", "latch",
                               Pose({0.0, 0.1, 0.2}, {0.3, 0.1, 0.0}), {1, 0, 0}, -1.0, 1.0));
  t.joints.push_back(MakeJoint("knob_joint", JointType::kContinuous, "door", "knob",
                               Pose({0.05, -0.2, 0.0}, {0.0, 1.2, 0.0}), {0, 0, 1}));
  t.joints.back().limits = JointLimits{-INFINITY, INFINITY, 1.0, 1.0};
  t.joints.push_back(MakeJoint("drawer_slide", JointType::kPrismatic, "body", "drawer",
                               Pose({0.05, 0.0, 0.3}, {0.0, 0.0, 0.05}), {1, 0, 0}, 0.0, 0.4));
  t.joints.push_back(MakeJoint("drawer_handle_fixed", JointType::kFixed, "drawer", "drawer_handle",
                               Pose({0.2, 0.0, 0.01}, {0.0, 0.3, 0.0})));
  return t;
}

/// A 6-DoF "floating" robot: world →base_x(P x)→ →base_y(P y)→ →base_yaw(R z)→
/// base_link →arm_z(P z, at t1)→ →arm_roll(R x, at t2)→ →arm_pitch(R y)→
/// →tcp_fixed(X_d)→ tcp. Every TCP pose is reachable in closed form
/// (FloatingRobotIk). Two locked "finger" joints (one a mimic) hang off tcp.
struct FloatingRobot {
  KinematicTree tree;
  Eigen::Vector3d t1{0.1, -0.05, 0.4};
  Eigen::Vector3d t2{0.2, 0.03, 0.1};
  Eigen::Isometry3d X_d = Pose({0.05, 0.02, 0.12}, {0.3, -0.2, 0.7});
};

inline FloatingRobot MakeFloatingRobot() {
  FloatingRobot r;
  KinematicTree& t = r.tree;
  t.name = "floating_robot";
  t.root_link = "world";
  for (const char* name :
       {"world", "bx", "by", "base_link", "lz", "lr", "lp", "tcp", "finger_a", "finger_b"}) {
    t.links.push_back(MakeLink(name, Pose({0.0, 0.0, 0.05}, {0.0, 0.0, 0.1})));
  }
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  auto translate = [](const Eigen::Vector3d& p) { return Pose(p, Eigen::Vector3d::Zero()); };
  t.joints.push_back(
      MakeJoint("base_x", JointType::kPrismatic, "world", "bx", I, {1, 0, 0}, -50, 50));
  t.joints.push_back(MakeJoint("base_y", JointType::kPrismatic, "bx", "by", I, {0, 1, 0}, -50, 50));
  t.joints.push_back(
      MakeJoint("base_yaw", JointType::kRevolute, "by", "base_link", I, {0, 0, 1}, -4, 4));
  t.joints.push_back(MakeJoint("arm_z", JointType::kPrismatic, "base_link", "lz", translate(r.t1),
                               {0, 0, 1}, -50, 50));
  t.joints.push_back(
      MakeJoint("arm_roll", JointType::kRevolute, "lz", "lr", translate(r.t2), {1, 0, 0}, -4, 4));
  t.joints.push_back(MakeJoint("arm_pitch", JointType::kRevolute, "lr", "lp", I, {0, 1, 0}, -4, 4));
  t.joints.push_back(MakeJoint("tcp_fixed", JointType::kFixed, "lp", "tcp", r.X_d));
  t.joints.push_back(MakeJoint("finger_a_joint", JointType::kPrismatic, "tcp", "finger_a",
                               translate({0, 0.02, 0}), {0, 1, 0}, 0, 0.04));
  JointDescription fb = MakeJoint("finger_b_joint", JointType::kPrismatic, "tcp", "finger_b",
                                  translate({0, -0.02, 0}), {0, -1, 0}, 0, 0.04);
  fb.mimic = Mimic{"finger_a_joint", 1.0, 0.0};
  t.joints.push_back(fb);
  return r;
}

/// [base_x, base_y, base_yaw, arm_z, arm_roll, arm_pitch] placing tcp at X_W_tcp.
/// R = Rz(ψ) Rx(r) Ry(β) R_d: r = asin(Q21), β = atan2(−Q20, Q22), ψ = atan2(−Q01, Q11)
/// for Q = R R_dᵀ; then [x, y, z] = p − Q p_d − Rz(ψ)(t1 + t2).
inline Eigen::Matrix<double, 6, 1> FloatingRobotIk(const FloatingRobot& r,
                                                   const Eigen::Isometry3d& X_W_tcp) {
  const Eigen::Matrix3d Q = X_W_tcp.linear() * r.X_d.linear().transpose();
  const double roll = std::asin(std::clamp(Q(2, 1), -1.0, 1.0));
  const double pitch = std::atan2(-Q(2, 0), Q(2, 2));
  const double yaw = std::atan2(-Q(0, 1), Q(1, 1));
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d w = X_W_tcp.translation() - Q * r.X_d.translation() - Rz * (r.t1 + r.t2);
  Eigen::Matrix<double, 6, 1> q;
  q << w.x(), w.y(), yaw, w.z(), roll, pitch;
  return q;
}

/// Uniform random values for the movable, non-mimic joints within limits
/// (continuous: [−π, π]).
inline std::map<std::string, double> RandomJointValues(const KinematicTree& tree,
                                                       std::mt19937& rng) {
  std::map<std::string, double> values;
  for (const JointDescription& j : tree.joints) {
    if (j.type == JointType::kFixed || j.mimic.has_value()) continue;
    double lo = -M_PI, hi = M_PI;
    if (j.limits.has_value() && std::isfinite(j.limits->lower) && std::isfinite(j.limits->upper)) {
      lo = j.limits->lower;
      hi = j.limits->upper;
    }
    values[j.name] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return values;
}

}  // namespace automoma::testing
