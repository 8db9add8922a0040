#pragma once
// Object-pose goals (planar push, rigid relocation): the small
// geometry that PlanTasks (planner.h, "Object pose goals") needs to plan a
// VKC whose object MOVES in the world — ChainConstraint kPlanar (a pushed
// chair: z, roll, pitch of F held) or kFree (a carried box: nothing held) —
// to a target pose X_WF* of the object's world-fixed link F (its original
// frame, vkc.h), instead of to object joint values.
//
// Frames as in vkc.h / chain_constraint.h: W world, F the original frame of
// the world-fixed link, X_WF(x) = X_WR · FK(x)[O'] · X_LF; B the robot's base
// link, placed by the virtual planar base: X_WB = X_WR · P(q_B),
// P(x, y, ψ) = Trans(x, y, 0) · Rz(ψ) (times the fixed placement of the
// base link, which cancels below).
//
// IK at a pose. For a fixed pose X_WF* the chain is FULLY closed: IK at the
// pose is VKC IK on a copy of the VKC with constraint kFixed and X_WF_target =
// X_WF* (ClosedAtPose). The copy has the same Model, DoF layout and object
// links; only the chain's residual changes (chain_constraint.h reads
// vkc.constraint, X_WF_target and, for kPlanar only, planar_a/b), so states,
// sphere models and collision costs bound to the original model apply as
// they are.
//
// Moving the base with the object (MoveBaseWithObject). A state x with the
// object at X_WF0 and a target X_WF1: Δ = X_WF1 · X_WF0⁻¹ (a world motion).
// With the arm and q_O unchanged, X_WB' = Δ · X_WB moves the whole robot, the
// TCP and the rigidly held object by Δ, so X_WF(x') = X_WF1 exactly when Δ is
// planar (a rotation about world z and a translation, the case of every
// planar target): q_B' = P⁻¹(X_WR⁻¹ · Δ · X_WR · P(q_B)), reading x, y and
// ψ = atan2(R₁₀, R₀₀) from the planar part. For a non-planar Δ the result is
// the planar part only (a seed, not a solution).
//
// Plane check (CheckObjectPoseGoal, kPlanar): the target must lie in the
// VKC's plane, |p*_z − p_z(X_WF_target)| ≤ 1 mm and ∠(R*ᵀ e_z, R_targetᵀ e_z)
// ≤ 0.01 rad, exactly the kPlanarDrift measure of the validator: only (x, y,
// yaw) are the goal.
//
// Pose error (ObjectPoseError): e_p = ‖p_WF(x) − p*‖ (m), e_R = ‖Log(R*ᵀ
// R_WF(x))‖ (rad). Every function is O(links) or O(1) beyond the Vkc copy
// (O(size of the model)).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string_view>

#include "absl/status/status.h"
#include "engine/vkc/vkc.h"

namespace automoma::tasks {

/// Plane tolerances of CheckObjectPoseGoal (m, rad).
inline constexpr double kPlanarGoalPositionTolerance = 1e-3;
inline constexpr double kPlanarGoalRotationTolerance = 1e-2;

/// OK when `X_WF` is a valid object-pose target for `vkc`; InvalidArgument
/// (message starting with `what`) when the VKC's constraint is kFixed (the
/// object cannot move), the pose is not finite or its rotation not
/// orthonormal (1e-6), or, for kPlanar, the pose leaves the VKC's plane
/// (see the header comment).
absl::Status CheckObjectPoseGoal(const Vkc& vkc, const Eigen::Isometry3d& X_WF,
                                 std::string_view what);

/// For kPlanar: X_WF moved exactly into the VKC's plane (the height of
/// vkc.X_WF_target, R = Rz(ψ) R_WF_target with ψ the yaw of R_WF R_WF_targetᵀ),
/// so a target accepted within tolerance gives a goal with zero chain
/// residual. Identity map for kFree / kFixed.
Eigen::Isometry3d ProjectOntoPlane(const Vkc& vkc, const Eigen::Isometry3d& X_WF);

/// A copy of `vkc` whose chain is fully closed at X_WF (constraint kFixed,
/// X_WF_target = X_WF); same model and DoF layout.
std::shared_ptr<const Vkc> ClosedAtPose(const Vkc& vkc, const Eigen::Isometry3d& X_WF);

/// X_WF(x) by forward kinematics. O(links).
Eigen::Isometry3d ObjectPoseAt(const Vkc& vkc, const Eigen::VectorXd& x);

/// x with its base DoFs moved so that the robot and the held object move by
/// Δ = X_WF_to · X_WF_from⁻¹ (header comment). Needs num_base_dofs == 3
/// (base_x, base_y, base_yaw); otherwise returns x unchanged.
Eigen::VectorXd MoveBaseWithObject(const Vkc& vkc, const Eigen::VectorXd& x,
                                   const Eigen::Isometry3d& X_WF_from,
                                   const Eigen::Isometry3d& X_WF_to);

struct PoseError {
  double position = 0.0;  // m
  double rotation = 0.0;  // rad
};
/// Distance of X_WF(x) from the target X_WF*.
PoseError ObjectPoseError(const Vkc& vkc, const Eigen::VectorXd& x,
                          const Eigen::Isometry3d& X_WF_goal);

/// Geodesic interpolation: p = (1−s) p_a + s p_b, R = R_a Exp(s Log(R_aᵀ R_b)).
Eigen::Isometry3d InterpolatePose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double s);

}  // namespace automoma::tasks
