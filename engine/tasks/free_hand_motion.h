#pragma once
// Free-hand motion: the robot alone, its hand empty, moving among
// an object that stands still — the release–move–regrasp transition of grasp
// switching (grasp_switch.h) and the "approach and grasp" phase of rigid
// object relocation are both made of these pieces.
//
// Frames (kinematic_tree.h notation): W world; E the robot's TCP frame
// (VkcRobot::end_effector_link, z = approach direction, pointing from the
// gripper INTO the handle: configs/objects/*.yaml); X_WE(r) its pose at
// robot configuration r by forward kinematics.
//
// The free-hand VKC (BuildFreeHandVkc). The robot VKC (virtual base x, y,
// yaw + arm) with a link-only dummy object held by the TCP under
// ChainConstraint::kFree: no chain rows, no object DoFs, state r = [q_B, q_M]
// (n_r DoFs: the robot part x.head(n − m) of any VKC of the same robot and
// root pose, so columns mean the same thing).
//
// The free-hand world (BuildFreeHandContext). The caller's scene (or, null,
// free space: bounds = a box of half extent free_space_extent around the
// object in x, y, z ∈ [−0.1, 2.3] m) with the element `object_element`
// replaced by the object as a STATIC scene element at X_WO and its
// joints at `object_joint_values` (original convention, by joint name;
// missing joints at the object's defaults). Its planning context
// (BuildPlanningContext) supplies the ESDF, sphere costs and the exact
// validator of the full world; two more exact validators implement the
// touch rule.
//
// THE TOUCH RULE. The gripper G = the robot links rigid with E (hand,
// fingers: no movable joint between) may touch the OBJECT — only the
// object, and only in a straight approach/retreat piece (fitted fingers
// around a bar). Such a piece is valid when it passes BOTH
//   (a) the full world with G left out of the world check, and
//   (b) the world without the object (scene only) with every link checked;
// the arm, base, self pairs, limits and velocities are checked as always.
// Every other piece (the moves) is checked strictly: the full world, every
// link. In free space (b) has an empty world (self, limits only).
//
// Straight TCP line (StraightTcpRetreat). From r_0, the TCP moves along its
// own −z (a retreat; reversed, an approach along +z into r_0) by d with a
// cosine profile
//   s_k = d · (1 − cos(π k / K)) / 2,   X_WE*(k) = X_WE(r_0) · Trans(0, 0, −s_k),
// k = 0..K. Each pose is solved by pose IK (strict: 1 mm / 0.01 rad) seeded
// by r_{k−1}; of the solutions the one nearest r_{k−1} (max-norm) is kept,
// and a step ‖r_k − r_{k−1}‖_∞ > max_ik_step (rad or m, any DoF) fails (the
// arm flipped to another IK branch). The orientation is constant and the
// positions collinear up to the IK tolerance.
//
// Free-hand move (PlanFreeHandMove). Trajopt kConfiguration on the
// free-hand VKC from r_a to r_b (num_waypoints, PlanOptions' dt, seeds,
// iterations, random seed, deadline) with the context's world, swept and
// self collision terms. The goal's continuous DoFs (base yaw) may come back
// unwrapped nearest the start (r_b + 2πk).
//
// A piece (ScaleAndValidatePiece). Waypoints at dt are time scaled and
// resampled (trajopt::TimeScaleAndResample, clamped cubic spline: the piece
// starts and ends at rest) at sample_dt, clamped into the joint limits (the
// spline may overshoot a bound a waypoint touches by ~1e-5), then validated
// exactly under the rule chosen (strict, or the touch rule).
//
// Approach and grasp (PlanApproach). From a robot start r_s (hand free) to
// a GRASP configuration r_g (TCP at the grasp on the object, e.g. the robot
// part of a VKC IK solution):
//   pre-grasp r_p = the last column of StraightTcpRetreat(r_g, d)
//   move      r_s → r_p    (PlanFreeHandMove; strict)
//   approach  r_p → r_g    (the retreat reversed; touch rule)
// spliced at r_p (kept once, continuous DoFs unwrapped across the splice:
// the last column equals r_g up to 2πk on the base yaw). Outcomes
// (PlanStatus): kInvalidInput (a state outside the joint limits),
// kStartInCollision (r_s collides in the full world, exact), kGoalInCollision
// (r_g collides under the touch rule, exact), kIkFail (the straight line has
// no IK or flips branch), kTrajoptFail (the move), kConstraintViolated (a
// piece fails validation), kTimedOut / kCancelled.
//
// Cost: BuildFreeHandContext = one BuildPlanningContext (sphere fitting of
// the robot, ESDF of the box around the object) + two FCL worlds; a straight
// line K small IK solves; a move one trajopt; a piece O(samples · FCL pairs).
// Thread safety: contexts are immutable; every function may run
// concurrently on one context.

#include <Eigen/Core>
#include <atomic>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "engine/objects/object_config.h"
#include "engine/scene/scene.h"
#include "engine/tasks/planner.h"
#include "engine/validate/collision_world.h"
#include "engine/validate/validator.h"
#include "engine/vkc/vkc.h"

namespace automoma::tasks {

/// Name of the free-hand VKC's dummy object link (held by the TCP).
inline constexpr const char* kFreeHandDummyLink = "free_hand_dummy";

/// The free-hand VKC of the header comment, the robot root at X_W_robot_root
/// (the same as the task VKCs'). Errors: BuildVkc's.
absl::StatusOr<std::shared_ptr<const Vkc>> BuildFreeHandVkc(
    const RobotDescription& robot, const Eigen::Isometry3d& X_W_robot_root);

/// The object standing still among the scene.
struct FreeHandWorld {
  std::shared_ptr<const ObjectDescription> object;         // required
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();  // X_WO, the object's root frame in W
  /// Joint values, original convention, by joint name; missing = defaults.
  std::map<std::string, double> object_joint_values;
  /// The rest of the world; null = free space. When it holds an element
  /// named object_element, that element is replaced by the object.
  const SceneDescription* scene = nullptr;
  std::string object_element;
};

struct FreeHandContextOptions {
  /// Planning context of the free-hand VKC (ESDF resolution, spheres,
  /// collision terms, validator options, ignore_tags).
  PlanningContextOptions context = [] {
    PlanningContextOptions o;
    o.esdf_resolution = 0.03;
    return o;
  }();
  /// Free space: half extent (m) of the world box around the object in x, y.
  double free_space_extent = 2.0;
};

/// Everything of one free-hand world (immutable, shared).
struct FreeHandContext {
  /// Full world (object included), every link checked: the strict rule.
  std::shared_ptr<const PlanningContext> context;
  /// Touch rule (a): the full world, the gripper links out of the world check.
  std::shared_ptr<const validate::ValidationContext> gripper_free;
  /// Touch rule (b): the world without the object, every link checked.
  std::shared_ptr<const validate::ValidationContext> without_object;
  /// The gripper G (model link names, the dummy link excluded).
  std::vector<std::string> gripper_links;
  /// The scene the context was built from (object element included).
  SceneDescription scene;
  /// Owned for the validators' checkers.
  std::shared_ptr<const validate::SceneCollisionWorld> world, world_without_object;
};

/// The free-hand world of the header comment. Errors: InvalidArgument (null
/// vkc/object, free_space_extent ≤ 0), and those of BuildPlanningContext,
/// BuildCollisionWorld and MakeValidationContext.
absl::StatusOr<FreeHandContext> BuildFreeHandContext(std::shared_ptr<const Vkc> free_hand,
                                                     const RobotDescription& robot,
                                                     const FreeHandWorld& world,
                                                     const FreeHandContextOptions& options = {});

struct StraightLineOptions {
  double distance = 0.08;  // d (m) along the TCP's −approach axis (≥ 0)
  /// The approach axis in the TCP frame: z in the grasp convention, else
  /// TcpApproachAxis(robot) (a hand that approaches along x).
  Eigen::Vector3d tcp_approach = Eigen::Vector3d::UnitZ();
  int steps = 8;              // K ≥ 1
  double max_ik_step = 0.25;  // rad or m, per DoF between steps (> 0)
};

/// The robot's approach axis in its TCP frame (X_GraspTcp maps it to the
/// grasp convention's z).
inline Eigen::Vector3d TcpApproachAxis(const RobotDescription& robot) {
  return robot.X_GraspTcp.linear().transpose() * Eigen::Vector3d::UnitZ();
}

struct StraightLine {
  bool ok = false;
  std::string message;   // why not ok
  Eigen::MatrixXd path;  // n_r × (K+1), column 0 = r_0; empty when not ok
};

/// The straight retreat of the header comment from r0 (size n_r; the IK's
/// joint weights from `dof`, randomness from `seed`). Errors:
/// InvalidArgument (sizes, options) and SolveIk's; "no solution" and branch
/// flips are ok = false.
absl::StatusOr<StraightLine> StraightTcpRetreat(const Vkc& free_hand, const VkcDofVectors& dof,
                                                const Eigen::VectorXd& r0,
                                                const StraightLineOptions& options, uint64_t seed);

struct FreeHandMove {
  bool ok = false;
  trajopt::TrajoptOutcome outcome = trajopt::TrajoptOutcome::kTrajoptFail;
  std::string message;        // "<outcome> <trajopt's message>" when not ok
  Eigen::MatrixXd waypoints;  // n_r × num_waypoints at PlanOptions::dt (when ok)
  double cost = 0.0;
};

/// The free-hand move of the header comment (num_waypoints ≥ 3). Errors:
/// OptimizeTrajectories'. `stop` is the caller's cancel/deadline.
absl::StatusOr<FreeHandMove> PlanFreeHandMove(const PlanningContext& context,
                                              const Eigen::VectorXd& from,
                                              const Eigen::VectorXd& to, int num_waypoints,
                                              const PlanOptions& options,
                                              const StopCondition& stop = {});

enum class PieceRule {
  kStrict,          // full world, every link
  kGripperMayTouch  // the touch rule (straight approach/retreat only)
};

struct FreeHandPiece {
  Eigen::MatrixXd samples;            // n_r × K at sample_dt
  validate::ValidationReport report;  // under the piece's rule (the first failing check)
  /// The samples also pass the strict rule (the gripper touched nothing).
  bool touch_free = false;
};

/// Time scaling, resampling, clamping and validation of a piece (header
/// comment). Errors: TimeScaleAndResample's.
absl::StatusOr<FreeHandPiece> ScaleAndValidatePiece(const FreeHandContext& context,
                                                    const Eigen::MatrixXd& waypoints, double dt,
                                                    double sample_dt, PieceRule rule,
                                                    const validate::ValidationOptions& validation);

/// Validates already timed samples under `rule` (what ScaleAndValidatePiece
/// does after scaling): touch rule = (a) then (b) of the header comment.
validate::ValidationReport ValidateFreeHandSamples(const FreeHandContext& context,
                                                   const Eigen::MatrixXd& samples, double sample_dt,
                                                   PieceRule rule,
                                                   const validate::ValidationOptions& validation);

/// Continuous DoFs (the base yaw) made continuous from column to column:
/// each step wrapped into (−π, π] and accumulated. O(n · T).
void UnwrapContinuousDofs(const Model& model, Eigen::MatrixXd& X);

struct ApproachOptions {
  StraightLineOptions approach;  // d = the pre-grasp distance
  int move_waypoints = 32;       // trajopt waypoints of the move (≥ 3)
};

struct ApproachResult {
  PlanStatus status = PlanStatus::kTrajoptFail;
  std::string message;
  /// n_r × T at dt: the move's samples, then the approach's (r_p once).
  Eigen::MatrixXd waypoints;
  double dt = 0.0;
  /// Column of r_p: the move is [0, approach_begin], the approach
  /// [approach_begin, T).
  int approach_begin = -1;
  Eigen::VectorXd pre_grasp;                       // r_p (when found)
  validate::ValidationReport move_validation;      // strict
  validate::ValidationReport approach_validation;  // touch rule
  bool approach_touch_free = false;                // the approach passes the strict rule too
  double ik_s = 0.0, trajopt_s = 0.0, validate_s = 0.0, total_s = 0.0;
};

/// Approach and grasp (header comment) in `context` from `start` to `grasp`
/// (both size n_r). sample_dt = options.interpolation_dt, or 0.02 s when
/// that is ≤ 0; PlanOptions also gives dt, trajopt seeds/iterations,
/// random_seed, time_budget_s (tightening `stop`) and validation. Errors:
/// InvalidArgument (null context, sizes, bad options); outcomes are in the
/// status.
absl::StatusOr<ApproachResult> PlanApproach(const FreeHandContext& context,
                                            const Eigen::VectorXd& start,
                                            const Eigen::VectorXd& grasp,
                                            const PlanOptions& options,
                                            const ApproachOptions& approach_options = {},
                                            const StopCondition& stop = {});

// Rigid-object relocation ("approach and grasp, then carry to a
// target placement pose"; PlanRelocation). For a rigid object (m = 0
// object DoFs, ChainConstraint::kFree, e.g. configs/objects/box.yaml placed
// released above its support, planner.h 5.) and one grasp g:
//  1. carry first: PlanTasks on the carry context (the object's kFree VKC
//     for grasp g, its world without the object) with PlanItem{
//     goal_object_pose = X_WF*}: the planner's own IK closes the chain at
//     the object's start pose (vkc.X_WF_target) and plans the carry. Its
//     first validated sample is the GRASP configuration r_g; with m = 0 the
//     VKC state is the robot state, a free-hand state as it stands;
//  2. approach: PlanApproach(start, r_g) in the free-hand world (the object
//     static at its start pose) — the gripper may touch only that object,
//     only in the straight approach;
//  3. splice: the approach's samples, then the carry's validated samples
//     without their first column (= r_g; both parts are at rest there,
//     clamped splines, so velocity/acceleration limits hold across the
//     junction), UnwrapContinuousDofs over the whole. grasp_schedule = −1
//     (hand free) on [0, carry_begin), g from carry_begin (the junction:
//     the hand closes there) on.
// Verdict: kSuccess when both parts are; otherwise the first failing
// part's status (the carry is planned first). Both parts must sample at the
// same spacing (PlanOptions::interpolation_dt, 0 = 0.02 s).

struct RelocationResult {
  /// The spliced plan: status, message, waypoints (n × T at dt), validation
  /// (the carry's, or the first failing part's), grasp_schedule, timings
  /// summed (the approach's IK/trajopt/validate added to the carry's).
  PlanResult plan;
  ApproachResult approach;
  PlanResult carry;      // as PlanTasks returned it
  int carry_begin = -1;  // column of r_g in plan.waypoints
};

/// Rigid relocation (comment above): `carry` is the object's kFree planning
/// context for grasp `grasp_index` (recorded in the schedule), `world` the
/// free-hand context with the object at its start pose (carry.vkc's
/// X_WF_target), `start` a robot state (size n_r), X_WF_goal the target
/// pose of the object's root frame F. Errors: InvalidArgument (a carry VKC
/// that is not kFree rigid, robot DoFs that differ from the free hand's,
/// sizes, options) and those of PlanTasks / PlanApproach.
absl::StatusOr<RelocationResult> PlanRelocation(
    const PlanningContext& carry, int grasp_index, const FreeHandContext& world,
    const Eigen::VectorXd& start, const Eigen::Isometry3d& X_WF_goal, const PlanOptions& options,
    const ApproachOptions& approach_options = {}, const StopCondition& stop = {});

}  // namespace automoma::tasks
