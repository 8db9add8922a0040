#include "engine/tasks/object_pose_goal.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_format.h"
#include "engine/kinematics/model.h"
#include "engine/vkc/chain_constraint.h"
#include "engine/vkc/so3.h"

namespace automoma::tasks {
namespace {

// P(x, y, ψ) of the header comment.
Eigen::Isometry3d PlanarPose(double x, double y, double yaw) {
  Eigen::Isometry3d P = Eigen::Isometry3d::Identity();
  P.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  P.translation() = Eigen::Vector3d(x, y, 0.0);
  return P;
}

}  // namespace

absl::Status CheckObjectPoseGoal(const Vkc& vkc, const Eigen::Isometry3d& X_WF,
                                 std::string_view what) {
  if (vkc.constraint == ChainConstraint::kFixed) {
    return absl::InvalidArgumentError(
        absl::StrFormat("%s needs a VKC whose object moves (chain constraint planar or free); this "
                        "VKC's object is fixed to the "
                        "world (constraint fixed): give goal_object (joint values) instead",
                        what));
  }
  if (!X_WF.matrix().allFinite())
    return absl::InvalidArgumentError(absl::StrFormat("%s is not finite", what));
  const Eigen::Matrix3d R = X_WF.linear();
  if (!(R.transpose() * R).isApprox(Eigen::Matrix3d::Identity(), 1e-6) || R.determinant() < 0.0) {
    return absl::InvalidArgumentError(absl::StrFormat("%s: the rotation is not orthonormal", what));
  }
  if (vkc.constraint == ChainConstraint::kPlanar) {
    const double dz = std::abs(X_WF.translation().z() - vkc.X_WF_target.translation().z());
    const Eigen::Vector3d v = R.transpose().col(2);
    const Eigen::Vector3d c = vkc.X_WF_target.linear().transpose().col(2);
    const double tilt = std::acos(std::clamp(v.dot(c), -1.0, 1.0));
    if (dz > kPlanarGoalPositionTolerance || tilt > kPlanarGoalRotationTolerance) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "%s leaves the planar constraint's plane: height off by %.4g m, tilt %.4g rad "
          "(tolerances %g m, %g rad); "
          "only x, y and yaw may change",
          what, dz, tilt, kPlanarGoalPositionTolerance, kPlanarGoalRotationTolerance));
    }
  }
  return absl::OkStatus();
}

Eigen::Isometry3d ProjectOntoPlane(const Vkc& vkc, const Eigen::Isometry3d& X_WF) {
  if (vkc.constraint != ChainConstraint::kPlanar) return X_WF;
  const Eigen::Matrix3d& R_target = vkc.X_WF_target.linear();
  const Eigen::Matrix3d R_rel = X_WF.linear() * R_target.transpose();
  const double yaw = std::atan2(R_rel(1, 0), R_rel(0, 0));
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_target;
  out.translation() = Eigen::Vector3d(X_WF.translation().x(), X_WF.translation().y(),
                                      vkc.X_WF_target.translation().z());
  return out;
}

std::shared_ptr<const Vkc> ClosedAtPose(const Vkc& vkc, const Eigen::Isometry3d& X_WF) {
  auto closed = std::make_shared<Vkc>(vkc);
  closed->constraint = ChainConstraint::kFixed;
  closed->X_WF_target = X_WF;
  return closed;
}

Eigen::Isometry3d ObjectPoseAt(const Vkc& vkc, const Eigen::VectorXd& x) {
  Data data(vkc.model);
  ForwardKinematics(vkc.model, data, x, vkc.X_W_robot_root);
  return FixedLinkPose(vkc, data);
}

Eigen::VectorXd MoveBaseWithObject(const Vkc& vkc, const Eigen::VectorXd& x,
                                   const Eigen::Isometry3d& X_WF_from,
                                   const Eigen::Isometry3d& X_WF_to) {
  if (vkc.num_base_dofs != 3) return x;
  const Eigen::Isometry3d delta = X_WF_to * X_WF_from.inverse();
  const Eigen::Isometry3d& X_WR = vkc.X_W_robot_root;
  const Eigen::Isometry3d P = X_WR.inverse() * delta * X_WR * PlanarPose(x[0], x[1], x[2]);
  Eigen::VectorXd out = x;
  out[0] = P.translation().x();
  out[1] = P.translation().y();
  // Keep ψ on the branch nearest the old value (continuous yaw).
  const double yaw = std::atan2(P.linear()(1, 0), P.linear()(0, 0));
  out[2] = x[2] + std::remainder(yaw - x[2], 2.0 * M_PI);
  return out;
}

PoseError ObjectPoseError(const Vkc& vkc, const Eigen::VectorXd& x,
                          const Eigen::Isometry3d& X_WF_goal) {
  const Eigen::Isometry3d X_WF = ObjectPoseAt(vkc, x);
  PoseError e;
  e.position = (X_WF.translation() - X_WF_goal.translation()).norm();
  e.rotation = so3::Log(X_WF_goal.linear().transpose() * X_WF.linear()).norm();
  return e;
}

Eigen::Isometry3d InterpolatePose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b,
                                  double s) {
  const Eigen::Vector3d phi = so3::Log(a.linear().transpose() * b.linear());
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  const double angle = phi.norm();
  const Eigen::Matrix3d step = angle < 1e-12
                                   ? Eigen::Matrix3d::Identity()
                                   : Eigen::AngleAxisd(s * angle, phi / angle).toRotationMatrix();
  out.linear() = a.linear() * step;
  out.translation() = (1.0 - s) * a.translation() + s * b.translation();
  return out;
}

}  // namespace automoma::tasks
