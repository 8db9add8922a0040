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
//  0. Inputs (kInvalidInput): sizes, finite values, joint limits of the
//     start and a joint goal; a link-pose goal's link (a robot link), pose
//     (finite, a rotation) and mask (entries 0 or 1, at least one set, not
//     exactly one rotation axis: IK's rule, ik.h); a warm start of n_r × T
//     finite values; with fixed_base a joint goal whose base DoFs differ
//     from the start's.
//  1. Start. Collision — the sphere model first (SpherePenetration: world
//     ESDF, floor, self pairs, penetration ≤ collision.tolerance); a start
//     the spheres reject is checked by the exact checker
//     (validate::ValidateState: limits, world, floor, self), which DECIDES:
//     exact-colliding → kStartInCollision (PlanResult::validation names the
//     contact); exact-free → accepted, PlanResult::start_exact_override.
//  2. Goal. kJoints: the given state, checked like the start
//     (kGoalInCollision, goal_exact_override). kLinkPose: VKC pose IK
//     (SolveVkcIk) of the link (default the end effector) to X_WL with the
//     axis mask, strict tolerances (1 mm / 0.01 rad on the active axes),
//     ik_iterations, seeds = the start + ik_seeds (perturbations of it,
//     then uniform), stopping at 4·ik_clusters unique answers; a second
//     round with the context's IK collision costs (every seed) only when no
//     answer of the first passes the collision rule of 1. The answers that
//     pass are clustered (k-means++) to ≤ ik_clusters goals, ordered
//     sphere-free first, then nearest the start (weighted joint distance);
//     none → kIkFail (no answer), kGoalInCollision (answers, all colliding).
//     With fixed_base the base DoFs are held at the start's.
//  3. Trajopt. kConfiguration from start to each goal in turn (at most
//     max_pairs), trajopt_seeds seeds (the line, or the warm start for the
//     first goal, then sine bumps), the collision terms. Fixed base: the
//     spheres of links that only the base DoFs move are constants, so
//     their world/swept/floor terms and the self pairs between two of them
//     are left out (their overshoot into a nearby obstacle would be an
//     imagined violation no trajectory can clear; the exact validator
//     still checks those links). Where an endpoint was accepted by the
//     exact override and the terms see it penetrate by A > tolerance, the
//     terms RAMP IN over the first / last ramp_waypoints waypoints
//     (RampedCollisionTerm, collision_terms.h: rows scaled by t/R, A
//     allowed at the endpoint and shrinking to 0 at R), so trajopt is not
//     asked to clear a penetration the sphere model imagines.
//  4. Geometric seeds (unless disabled). When no goal gave a validated
//     trajectory in 3. (trajopt failed, or its result did not validate):
//     for each goal in turn PlanGeometricPath (geometric_path.h: RRT-Connect
//     over the exact checker, simplified; geometric_time_budget_s, seeded
//     per item and goal), ResamplePath to T waypoints (joint weights), used
//     as trajopt's seed 0 (source kTrajoptGeometricSeed). If that does not
//     validate either, the geometric path itself, timed with rest at every
//     vertex (TimeStraightSegments, spline_repair.h: samples on the
//     straight edges the planner checked, so they are the densified path),
//     is returned when it validates (source kGeometricPath; its waypoints
//     are then those samples at sample_dt).
//  5. Returned = validated (TimeScaleAndValidate, spline_repair.h): each
//     trajectory is time scaled, resampled at interpolation_dt (0 = 0.02 s)
//     and clamped into the limits, and ValidateTrajectory checks THOSE
//     samples (limits, velocity, acceleration, exact collision between
//     samples). When the spline leaves the waypoints' validity (it bulges
//     between knots) and the knot polyline is valid, it is repaired: the
//     knots densified (midpoints inserted, time scaled again), up to
//     max_spline_repairs times, then the straight-segment timing of the
//     knots as the last resort. PlanResult::spline_repairs = the
//     densifications, + 1 when the last resort was used. validate = false
//     skips the validation and the repair (the spline is returned).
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
  /// Wall clock of one PlanGeometricPath call (one per goal tried; > 0,
  /// finite), within the item's time_budget_s.
  double geometric_time_budget_s = 1.0;
  /// Waypoints over which the collision terms ramp in at an endpoint the
  /// exact checker accepted (≥ 1).
  int ramp_waypoints = 4;
  /// Densifications of a spline that fails validation, in [0, 6] (each
  /// doubles the knots).
  int max_spline_repairs = 3;
};

/// Plans every item (header comment); results in item order. `plan`
/// supplies num_waypoints, dt, IK and trajopt seeds/iterations,
/// fixed_base, random_seed, num_threads, time_budget_s, validate and the
/// validation options. Results: waypoints (n_r × T at dt: the optimizer's;
/// kGeometricPath: the returned samples), timed (the validated samples),
/// validation (of the returned samples, or of the last trajectory tried /
/// the colliding endpoint), source, spline_repairs, the two exact
/// overrides, num_starts = 1, num_goals (after clustering), pairs_tried
/// (trajopt calls), timings (the geometric planner counts as trajopt_s).
/// Errors: InvalidArgument for bad options or a context that is not a
/// robot-motion context.
absl::StatusOr<std::vector<PlanResult>> PlanRobotMotion(const PlanningContext& context,
                                                        std::span<const RobotMotionItem> items,
                                                        const PlanOptions& plan,
                                                        const RobotMotionOptions& motion = {},
                                                        const StopCondition& stop = {});

}  // namespace automoma::tasks
