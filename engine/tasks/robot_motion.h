#pragma once
// Robot-only motion planning: the arm (and the base) of a robot with an
// empty hand, from a start state to a joint goal, a link-pose goal or a
// grasp, around the obstacles of a scene — a real robot's most basic
// request, and the MotionBenchMaker problem shape.
//
// The robot VKC (BuildRobotMotionContext). BuildFreeHandVkc (free_hand_motion.h):
// the robot with a link-only dummy object under ChainConstraint::kFree, so
// the state is the robot state r = [q_B, q_M] (n_r DoFs; a robot without a
// virtual base has n_r = its arm DoFs), no chain rows. Its PlanningContext
// (BuildPlanningContext with no object element) supplies the ESDF, sphere
// costs and the exact validator.
//
// Pipeline per item:
//  1. Start. Checked: size, joint limits (kInvalidInput), then collision —
//     the sphere model first (world ESDF, floor, self pairs, penetration ≤
//     collision.tolerance); a start the spheres reject is checked by the
//     exact checker (the validator's world, floor and self checkers), which
//     DECIDES: exact-colliding → kStartInCollision; exact-free → accepted,
//     PlanResult::start_exact_override = true.
//  2. Goal. kJoints: the given state, checked like the start
//     (kGoalInCollision, goal_exact_override). kLinkPose: pose IK of the
//     link (default the end effector) to X_WL* with the axis mask, strict
//     tolerances (1 mm / 0.01 rad on the active axes), ik_seeds random seeds
//     plus the start, filtered by the same collision rule and clustered to
//     ≤ ik_clusters goals, nearest the start (weighted joint distance) first;
//     none → kIkFail (kGoalInCollision when IK solutions exist and all
//     collide). With fixed_base the base DoFs are held at the start's.
//  3. Trajopt. kConfiguration from start to each goal in turn
//     (trajopt_seeds seeds: the line / warm start, then sine bumps), the
//     context's collision terms. Where an endpoint was accepted by the
//     exact override, the collision terms RAMP IN over the first / last
//     ramp_waypoints waypoints (weight and violation scaled by t/R), so
//     trajopt is not asked to clear a penetration the sphere model imagines.
//  4. Geometric seeds (unless disabled). When every trajopt seed fails for
//     every goal: RRT-Connect (OMPL) in joint space over the exact checker
//     (states: limits + world + floor + self; edges: CheckMotion at the
//     validation resolution), simplified (shortcut + smoothing), then
//     resampled to T waypoints by arc length and used as trajopt's seed 0.
//     Trajopt then smooths and time-parameterizes it (source
//     kTrajoptGeometricSeed). If trajopt still fails, the geometric path
//     itself — densified so no joint step exceeds the validation
//     resolution, time scaled at rest at every vertex (straight segments,
//     exact) — is returned when it validates (source kGeometricPath).
//  5. Returned = validated. Every successful trajectory is time scaled and
//     resampled at interpolation_dt (0 = 0.02 s), clamped into the limits,
//     and ValidateTrajectory checks THOSE samples (limits, velocity,
//     acceleration, exact collision between samples). When the spline leaves
//     the waypoints' validity (it bulges between knots), it is repaired: the
//     knot polyline is densified (midpoints inserted, time scaled again),
//     up to max_spline_repairs times (PlanResult::spline_repairs); then the
//     straight-segment timing of 4. is the last resort.
// Outcomes are per item (PlanStatus), never errors; an error Status is for
// malformed calls (bad options, sizes). Determinism, budgets and threads as
// PlanTasks (planner.h): randomness keyed by (random_seed, stream_index),
// time_budget_s per item, `stop` checked between stages and inside IK,
// trajopt and the geometric planner (OMPL's own RNG is seeded per item).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "engine/common/stop.h"
#include "engine/kinematics/robot.h"
#include "engine/scene/scene.h"
#include "engine/tasks/planner.h"

namespace automoma::tasks {

/// The robot VKC and its planning context in `scene` (null = free space).
/// Errors: BuildFreeHandVkc's and BuildPlanningContext's.
absl::StatusOr<std::shared_ptr<const PlanningContext>> BuildRobotMotionContext(
    const RobotDescription& robot, const SceneDescription* scene,
    const PlanningContextOptions& options = {});

struct RobotMotionGoal {
  enum class Kind { kJoints, kLinkPose };
  Kind kind = Kind::kJoints;
  Eigen::VectorXd joints;  // kJoints: robot state, size n_r
  /// kLinkPose: the link (model link name; empty = the end effector) and
  /// its target pose in W, per-axis activation (x, y, z, rx, ry, rz) in the
  /// target frame (1 = constrained, 0 = free).
  std::string link;
  Eigen::Isometry3d X_WL = Eigen::Isometry3d::Identity();
  Eigen::Matrix<double, 6, 1> axis_mask = Eigen::Matrix<double, 6, 1>::Ones();
};

struct RobotMotionItem {
  Eigen::VectorXd start;  // size n_r
  RobotMotionGoal goal;
  Eigen::MatrixXd initial_trajectory;  // optional warm start, n_r × T
  int stream_index = -1;               // as PlanItem::stream_index
};

struct RobotMotionOptions {
  /// Geometric seeds (4. of the header comment).
  bool geometric_seeds = true;
  double geometric_time_budget_s = 1.0;  // RRT-Connect solve, per item (> 0)
  /// Waypoints over which the collision terms ramp in at an endpoint the
  /// exact checker accepted (≥ 1).
  int ramp_waypoints = 4;
  int max_spline_repairs = 3;  // ≥ 0
};

/// Plans every item (header comment); results in item order. `plan`
/// supplies num_waypoints, dt, IK and trajopt seeds/iterations,
/// fixed_base, random_seed, num_threads, time_budget_s, validate and the
/// validation options. Errors: InvalidArgument for bad options or a
/// context that is not a robot-motion context.
absl::StatusOr<std::vector<PlanResult>> PlanRobotMotion(const PlanningContext& context,
                                                        std::span<const RobotMotionItem> items,
                                                        const PlanOptions& plan,
                                                        const RobotMotionOptions& motion = {},
                                                        const StopCondition& stop = {});

}  // namespace automoma::tasks
