#pragma once
// Task planning on a VKC (DESIGN.md §3 pipeline, paper §IV): for one
// (robot, object, grasp, scene) VKC, plan whole-body trajectories that move
// the object joints from a start to a goal state with the chain closed,
// collision-free, within limits, and validated independently.
//
// Pipeline per PlanItem (x = [q_B, q_M, q_O], vkc.h):
//  1. Starts. start_state when given (checked: size, limits, chain closed
//     within 1 mm / 0.01 rad, sphere model collision-free), else VKC IK at
//     start_object (SolveVkcIk, strict 1 mm / 0.01 rad, seeds: the base in
//     front of the grasp frame facing it with the arm at its retract pose,
//     each such base pose that collides also slid back along the approach
//     until the base links' spheres clear the ESDF by 2 cm (free-floor
//     seeds, tried first), plus perturbations; IK rounds: plain IK first
//     (PlanOptions::ik_filter_first, default), then — only when none of its
//     solutions is collision-free — the same seeds with the context's sphere
//     costs, then every seed with the costs (another stream). The costs are
//     SOFT (robot spheres vs the ESDF and the floor half-space, self pairs; ≤ ik_collision_rows rows each);
//     every IK solution is then checked against the full sphere model (world
//     spheres incl. the object's, the floor, self pairs: penetration ≤
//     collision.tolerance) and the feasible ones are reduced to ≤
//     ik_clusters by k-means++ (ik_cluster.h).
//  2. Goals. goal_state when given (same checks), else goal_object: VKC IK
//     at the goal (seeded by the starts with q_O replaced, and the same
//     heuristic seeds; if that finds nothing, by continuation in steps of
//     ≤ 0.3 rad from the starts), filtered and clustered the same way. They
//     are GUESSES: trajopt's goal is kObjectJoints (q_O(x_{T−1}) =
//     goal_object exactly, the robot part of x_{T−1} free).
//  3. Pairs. starts × goals in rounds: round r takes, for each start i in
//     order, its r-th nearest goal (weighted joint distance, JointMetric),
//     so a bad start (an arm joint on its limit) cannot use up max_pairs;
//     pairs whose base yaw differs by more than
//     max_pair_yaw (default π/2, wrapped) are skipped — a larger base turn
//     while holding a handle is implausible (the reference run keeps ≤ 2 rad;
//     π/2 is stricter and prunes pairs that rarely succeed) — and at most
//     max_pairs are tried, one at a time: trajopt (TrajoptOptions from
//     PlanOptions; the context's collision terms: world ESDF, floor half-space, swept (robot
//     spheres, and the moving object's with a narrower band), self),
//     time scaling + resampling (samples clamped into the joint limits: the
//     spline may overshoot a bound a waypoint touches by ~1e-5), then
//     (validate on) ValidateTrajectory on the resampled samples at their
//     spacing; on a kFree VKC, samples that collide between waypoints whose
//     polyline is free are repaired (TimeScaleAndValidate, spline_repair.h;
//     PlanResult::spline_repairs). The FIRST pair that succeeds and
//     validates wins (PlanResult::source = kTrajopt).
//  4. Fixed base (PlanOptions::fixed_base): the base DoFs are held at each
//     start's q_B at every waypoint (trajopt on a VKC copy whose base limits
//     are pinned, lower = upper) and the goal IK fixes them too.
//  5. Object pose goals (PlanItem::goal_object_pose; planar push,
//     rigid relocation). On a VKC whose object moves (constraint kPlanar: a
//     pushed chair, z/roll/pitch of F held; kFree: a carried box, the
//     object rides on the TCP), the goal is a pose X_WF* of the object's
//     world-fixed link F (its original frame), not joint values. kFixed
//     VKCs reject it (kInvalidInput); a kPlanar target must lie in the
//     VKC's plane (1 mm / 0.01 rad, object_pose_goal.h), only (x, y, yaw)
//     is the goal. Starts: start_state, else IK with the chain fully closed
//     at start_object_pose (default: the build placement vkc.X_WF_target).
//     Goals: IK with the chain fully closed at X_WF* (a kFixed copy of the
//     VKC, object_pose_goal.h: same DoF layout), seeded by each start with
//     its base moved along with the object (MoveBaseWithObject: an exact
//     solution for a planar displacement within the base limits) and the
//     heuristic seeds; when that finds nothing, by continuation along the
//     geodesic from the start pose in steps of ≤ 0.25 m / 0.3 rad. q_O (m ≥
//     0 object DoFs, usually 0) at the start: start_object, else the
//     build-time values; at the goal: goal_object, else the start's. The
//     IK goals are EXACT: trajopt runs on the real (planar/free) VKC with
//     GoalType kConfiguration (the object then ends at X_WF*), the planar
//     chain rows at every waypoint (none for kFree). Validation as above
//     (kPlanarDrift for kPlanar), then the final sample's object pose must
//     be within (max_position_drift, max_rotation_drift) of X_WF* (else the
//     pair fails validation: kConstraintViolated when no pair is left).
//     Collision: the whole object moves, so every object link's spheres are
//     checked against the world (WorldSphereIndices, the validator's world
//     checker) and robot–object pairs other than the grasp stay checked.
//     Support contact (a box on a table): the planner has no contact rule;
//     the caller places the object RELEASED above its support surface by
//     more than the object spheres' overshoot plus the ESDF's voxel error
//     (measured on the box: the fine spheres reach 1.5 cm below its bottom;
//     2 cm fails IK feasibility, 2.5 cm passes; configs/objects/box.yaml
//     uses 3 cm: "released 3 cm above"), and every check stays exact.
//     Floor (PlanningContextOptions::floor_tags): not in the ESDF; the
//     planner's costs and sphere checks see it as the half-space z ≤ z_f
//     (FloorCollisionTerm, IkFloorCollisionCost) on every sphere but the
//     floor-resting links' (validate::FloorRestingLinks: base body and
//     wheels; a pushed chair's body, so its legs may rest on the floor; a
//     carried box is checked), and the validator keeps the floor in its
//     exact world with only those links excused.
// Outcomes are per item (PlanStatus), never errors; an error Status is for
// malformed calls (bad options, sizes).
//
// Determinism. Every random choice derives from (random_seed, item index =
// PlanItem::stream_index when set, else the position in `items`):
// IK seeds, clustering, trajopt seed perturbations. Items are distributed
// over num_threads threads; each item is planned start to end by one thread,
// so results (all but timings) are bitwise identical for any thread count,
// unless a budget, deadline or cancellation cuts work short.
//
// Budgets. PlanOptions::time_budget_s is PER ITEM (wall clock from the
// item's start; kTimedOut when exceeded before a success); the caller's
// StopCondition (a deadline for the whole call, a cancel flag or callback)
// is checked between stages and inside IK/trajopt.
//
// Grasp switching (paper §IV-C d) is PlanWithGraspSwitch (grasp_switch.h),
// built on PlanTasks; it fills PlanResult::grasp_schedule (PlanTasks
// leaves it empty: one grasp).
//
// Cost: per item, IK O(seeds · iterations · (links + spheres)), per tried
// pair trajopt O(iterations · T · n³ + T · (S + P)), validation O(T ·
// FCL pairs).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "engine/collision/exact_checker.h"
#include "engine/collision/self_collision.h"
#include "engine/collision/sphere_model.h"
#include "engine/common/stop.h"
#include "engine/ik/ik_cost.h"
#include "engine/kinematics/robot.h"
#include "engine/scene/scene.h"
#include "engine/sdf/esdf.h"
#include "engine/tasks/collision_terms.h"
#include "engine/trajopt/time_scaling.h"
#include "engine/trajopt/trajopt.h"
#include "engine/validate/validator.h"
#include "engine/vkc/vkc.h"

namespace automoma::tasks {

/// Everything constant for planning one (robot, object, grasp, scene) VKC;
/// built once, shared read-only across threads.
struct PlanningContext {
  std::shared_ptr<const Vkc> vkc;
  std::shared_ptr<const RobotDescription> robot;
  /// Spheres of every VKC link (robot + object), bound to vkc->model.
  std::shared_ptr<const collision::SphereModel> spheres;
  /// Indices of the spheres checked against the world (WorldSphereIndices).
  std::vector<int> world_spheres;
  /// The world spheres an IK answer's feasibility check uses. Under kFixed
  /// the object's own spheres are left out: with q_O held they sit where the
  /// task puts them whatever the robot does (a closed fridge door's fine
  /// spheres overshoot 1–2 mm into the cabinet beside it, exact geometry
  /// clear), so they would veto every answer; the exact validator checks
  /// the object's links against the scene, and trajopt's world term on them
  /// is a soft cost (tolerance +∞) under kFixed for the same reason.
  std::vector<int> feasibility_world_spheres;
  /// Sphere pairs of the self-collision cost (see BuildPlanningContext).
  std::shared_ptr<const collision::SelfCollisionModel> self;
  /// ESDF of the scene without the manipulated object; null = free space.
  std::shared_ptr<const sdf::Esdf> esdf;
  /// The independent checker (validate/validator.h), always present (with
  /// no world when there is no scene).
  std::shared_ptr<const validate::ValidationContext> validation;
  VkcDofVectors dof;  // weights and limits per VKC DoF
  /// Collision residual terms for trajopt (world + swept when an ESDF
  /// exists, self always), built from the fields above.
  std::vector<std::shared_ptr<const trajopt::ResidualTerm>> collision_terms;
  /// The same collision model as IK feasibility costs.
  std::vector<std::shared_ptr<const IkCostTerm>> ik_costs;
  /// Floor half-space z ≤ floor_z (FloorHeight; nullopt: no floor) and the
  /// spheres checked against it (FloorSphereIndices of world_spheres).
  std::optional<double> floor_z;
  std::vector<int> floor_spheres;
  CollisionTermOptions collision_options;
};

struct PlanningContextOptions {
  /// ESDF (when a scene is given): voxel size (m), and the margin (m) around
  /// the task box — the object element's bounds ∪ the robot's reach around it
  /// — that the field covers; the box is clipped to the scene bounds.
  double esdf_resolution = 0.02;
  double esdf_margin = 1.2;
  /// Scene elements with any of these tags are left out of the ESDF and the
  /// validator's world entirely (nothing checks them). Default none.
  std::vector<std::string> ignore_tags;
  /// Scene elements with any of these tags are the floor (FloorHeight): left
  /// out of the ESDF (the base's wheels rest on it and fitted spheres
  /// overshoot into it), checked analytically as the half-space z ≤ z_f by
  /// the planner's costs and sphere checks, and kept in the validator's
  /// exact world with only the floor-resting links excused
  /// (ValidationContextOptions::floor_elements). Empty = no floor handling
  /// (a floor element is then an ordinary obstacle, in the ESDF).
  std::vector<std::string> floor_tags = {"floor"};
  /// Spheres of the VKC links (no sphere config: every link is fitted).
  /// Default kCovering: milliseconds per link, and "spheres clear ⇒ exact
  /// checker clear"; kGreedyCover is tighter but ~0.1–0.5 s per link.
  /// Covering grids of at most 12 spheres per geometry with a 4 cm overshoot
  /// target: ~4× fewer spheres (~16× fewer self pairs) than the fitter's
  /// defaults (32, 2 cm) on summit_franka + wall_cabinet, still containing
  /// the geometry.
  collision::SphereModelOptions spheres = [] {
    collision::SphereModelOptions o;
    o.fitter = collision::SphereFitter::kCovering;
    o.covering.max_spheres = 12;
    o.covering.max_overshoot = 0.04;
    return o;
  }();
  /// Spheres of the object's MOVING links (the door, the drawer: object
  /// links not rigid with O'), which the world terms check against the
  /// scene. Generated kitchens hang wall cabinets 2 cm apart; the default
  /// grid above (12 spheres, a door panel 0.018 × 0.596 × 0.696 m) bulges
  /// 3.3 cm past the door's free edge, so the CLOSED door "penetrates" its
  /// neighbour by 1–2 cm whatever the robot does and every start fails.
  /// This finer grid (≤ 128 spheres: 1 × 10 × 12 cells on that door) bulges
  /// 1.3 cm. These fine spheres enter the WORLD checks only (world, swept,
  /// IK feasibility); the coarse ones stay for the self pairs (robot vs
  /// door), so the pair count does not grow. max_spheres ≤ 0 = the coarse
  /// spheres everywhere.
  collision::SphereModelOptions moving_object_spheres = [] {
    collision::SphereModelOptions o;
    o.fitter = collision::SphereFitter::kCovering;
    o.covering.max_spheres = 128;
    o.covering.max_overshoot = 0.01;
    return o;
  }();
  /// Activation band η (m) of the world terms for the moving object's
  /// spheres (collision.activation_distance for the robot's). The door's
  /// spheres move with q_O only, and a closed door flush with a neighbour
  /// starts inside a 2 cm band: the hinge cost then pushes q_O against the
  /// chain penalty, and trajopt ends with the chain open by ~1 mm / 0.012
  /// rad at the first waypoints (kitchen_level2/3). Penetration (the
  /// violation) is checked the same; the band only shapes the cost.
  double moving_object_activation = 0.002;
  /// Rows of each IK collision cost (world, self): active terms fill the
  /// rows in order, the overflow is folded into the last row as
  /// √(Σ ρ²) (same cost ½Σρ², Gauss–Newton on the sum), so IK's normal
  /// equations stay small whatever the number of sphere pairs.
  int ik_collision_rows = 24;
  /// Robot sphere config (cuRobo YAML) for the robot links; null = fit.
  std::shared_ptr<const collision::SphereConfig> sphere_config;
  /// Robot–robot link pairs whose kinematic path crosses at most this many
  /// movable joints get no self-collision cost (cuRobo's Franka ignore list
  /// does the same by hand: panda_link5 vs panda_hand, ...): fitted spheres
  /// of such near neighbours overlap where the meshes do not. The validator
  /// still checks them exactly. 0 = only the adjacency rule.
  int self_ignore_joint_distance = 2;
  /// Always-colliding detection samples for the self-collision mask.
  int always_colliding_samples = 300;
  CollisionTermOptions collision;
  /// Weight of object DoFs in the smoothness cost (MakeVkcDofVectors).
  double object_weight = 1.0;
  /// Validator options for the context (extra excluded links, pairs).
  validate::ValidationContextOptions validation;
};

/// The floor height z_f of `scene`: the top of its elements carrying one of
/// `floor_tags`. Supported: boxes with one axis vertical (any yaw), several
/// of them when their tops agree within 1 mm (z_f = the highest top); the
/// floor is then the whole half-space z ≤ z_f, also beyond the boxes' edges
/// (conservative). Refused (InvalidArgument, naming the element): a
/// floor-tagged element that is not a box, a tilted box, floors at
/// different heights (a step or a ramp is not a floor: tag it otherwise and
/// it becomes an ordinary obstacle). nullopt when no element is tagged.
absl::StatusOr<std::optional<double>> FloorHeight(const SceneDescription& scene,
                                                  const std::vector<std::string>& floor_tags);

/// Builds the context. `scene` may be null (free space); `object_element`
/// names the scene element that is the manipulated object (left out of the
/// ESDF and of the validator's world; may be empty). Self-collision mask:
/// adjacent pairs on the same side (robot–robot, object–object), robot–robot
/// pairs within self_ignore_joint_distance movable joints, robot links
/// rigid with the end effector vs object links (the grasp), always-colliding
/// pairs, sphere_config's ignore list. Errors: InvalidArgument (unknown
/// element, DoF mismatch, an unsupported floor: FloorHeight), and those of
/// sphere fitting, ESDF and validator construction.
absl::StatusOr<std::shared_ptr<const PlanningContext>> BuildPlanningContext(
    std::shared_ptr<const Vkc> vkc, const RobotDescription& robot, const SceneDescription* scene,
    const std::string& object_element, const PlanningContextOptions& options = {});

enum class PlanStatus {
  kSuccess,
  kIkFail,              // no collision-free start or goal configuration
  kStartInCollision,    // the given start_state collides (sphere model)
  kGoalInCollision,     // the given goal_state collides
  kTrajoptFail,         // every pair tried, no trajectory met the constraints
  kConstraintViolated,  // trajectories were found but none validated
  kTimedOut,
  kCancelled,
  kInvalidInput,  // malformed item (sizes, limits, chain not closed)
};
/// "success", "ik_fail", ...
std::string_view PlanStatusName(PlanStatus status);

struct PlanItem {
  std::optional<Eigen::VectorXd> start_state;   // full VKC state (closes the chain)
  std::optional<Eigen::VectorXd> start_object;  // q_O at start (VKC convention): IK finds the robot
  std::optional<Eigen::VectorXd> goal_state;    // full VKC state
  std::optional<Eigen::VectorXd> goal_object;   // q_O at the goal (VKC convention)
  Eigen::MatrixXd initial_trajectory;           // optional warm start, n × T
  /// Object-pose goal X_WF* (see 5. in the header comment): the world pose of
  /// the object's world-fixed link F at the goal. Only on kPlanar / kFree
  /// VKCs; excludes goal_state. goal_object, when also given, is q_O there.
  std::optional<Eigen::Isometry3d> goal_object_pose;
  /// Start pose X_WF for pose items without start_state; default the build
  /// placement vkc.X_WF_target.
  std::optional<Eigen::Isometry3d> start_object_pose;
  /// Index of the item in its caller's stream (≥ 0), used instead of its
  /// position in the `items` span to key its randomness: items merged into
  /// one batch from several calls then plan as they would alone. −1 = the
  /// position.
  int stream_index = -1;
};

struct PlanOptions {
  int num_waypoints = 32;
  double dt = 0.15;  // s, the optimizer's spacing
  // ---- IK (starts and goals).
  int ik_seeds = 64;
  int ik_clusters = 4;  // K: at most K starts × K goals
  int ik_iterations = 100;
  /// IK rounds: plain IK + the sphere-model filter first, the collision
  /// costs only when no plain solution is collision-free (as
  /// SolveCollisionFreeIk's kFilterFirst); false = the costs from round 1.
  /// Measured on the paper's kitchen job (bench/RESULTS.md "Dataset"): 1.9×
  /// faster at the same 64/72 valid on the earlier kitchens; on the current
  /// ones (72/72 valid) both orders run at the same rate within noise.
  /// Default true: never slower there, and SolveCollisionFreeIk's own
  /// measurement favours it 2.7–5×.
  bool ik_filter_first = true;
  double max_pair_yaw = M_PI / 2;  // rad; pairs turning the base more are skipped
  int max_pairs = 8;               // pairs tried per item at most
  // ---- Trajopt.
  int trajopt_seeds = 2;
  int trajopt_iterations = 100;  // LM iterations per seed
  /// Time-scaled output sampling (s); 0 = TimeScalingOptions default.
  double interpolation_dt = 0.0;
  bool fixed_base = false;
  uint64_t random_seed = 0;
  int num_threads = 1;  // over items; 0 = hardware concurrency
  double time_budget_s =
      std::numeric_limits<double>::infinity();  // per item (tightens the caller's stop)
  // ---- Validation.
  bool validate = true;
  validate::ValidationOptions validation;
};

/// What produced a successful trajectory (robot_motion.h's fallbacks).
enum class PlanSource {
  kNone,                  // no trajectory
  kTrajopt,               // trajopt from its own seeds
  kTrajoptGeometricSeed,  // trajopt seeded by a geometric path
  kGeometricPath,         // the densified, time-scaled geometric path itself
};
std::string_view PlanSourceName(PlanSource source);

struct PlanTimings {
  double ik_s = 0.0, trajopt_s = 0.0, validate_s = 0.0, total_s = 0.0;
};

struct PlanResult {
  PlanStatus status = PlanStatus::kTrajoptFail;
  std::string message;
  Eigen::MatrixXd waypoints;  // n × T (the optimizer's; last tried on failure, may be empty)
  double dt = 0.0;
  std::optional<trajopt::TimedTrajectory> timed;
  validate::ValidationReport validation;  // of the validated trajectory (the last one tried)
  PlanTimings timings;
  double cost = 0.0;                  // trajopt cost F(X) of `waypoints` (collision terms included)
  int num_starts = 0, num_goals = 0;  // after clustering
  int pairs_tried = 0;
  /// Grasp index per waypoint of `waypoints`, filled by grasp switching
  /// (grasp_switch.h); empty from PlanTasks (one grasp).
  std::vector<int> grasp_schedule;
  /// Object-pose items: distance of the object's final pose (last validated
  /// sample, or the last waypoint without validation) from goal_object_pose
  /// (object_pose_goal.h, ObjectPoseError); 0 otherwise.
  double goal_pose_position_error = 0.0;  // m
  double goal_pose_rotation_error = 0.0;  // rad
  PlanSource source = PlanSource::kNone;
  /// Repairs of the time-scaled spline before it validated (robot_motion.h).
  int spline_repairs = 0;
  /// The start / goal collided in the sphere model but the exact checker
  /// found it free, and decided (robot_motion.h).
  bool start_exact_override = false;
  bool goal_exact_override = false;
};

/// Runs plan_item(k) for every k < num_items on min(num_threads (0 =
/// hardware concurrency), num_items) threads that take items from a shared
/// counter (one item start to end per thread); the caller's thread alone
/// when that is 1.
void ForEachItem(int num_items, int num_threads, const std::function<void(int)>& plan_item);

/// Plans every item (see the header comment); results in item order.
/// Errors: InvalidArgument for bad options.
absl::StatusOr<std::vector<PlanResult>> PlanTasks(const PlanningContext& context,
                                                  std::span<const PlanItem> items,
                                                  const PlanOptions& options,
                                                  const StopCondition& stop = {});

/// The checks PlanTasks applies to its options (InvalidArgument naming the
/// field); robot_motion.h shares them.
absl::Status CheckPlanOptions(const PlanOptions& options);

/// Worst penetration (m; negative = clearance) of the context's sphere model
/// at state x: world spheres vs the ESDF and the floor half-space, and the
/// self pairs — what PlanTasks compares with collision.tolerance to decide
/// that a start, goal or IK answer collides.
double SpherePenetration(const PlanningContext& context, const Eigen::VectorXd& x);

/// A copy of `vkc` whose base DoFs are pinned (lower = upper) at x's values
/// (fixed-base planning: trajopt then never moves them).
std::shared_ptr<const Vkc> PinnedBaseVkc(const Vkc& vkc, const Eigen::VectorXd& x);

}  // namespace automoma::tasks
