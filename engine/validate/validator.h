#pragma once
// Trajectory validation (DESIGN.md, paper §IV-D): the independent
// pass/fail verdict on a VKC trajectory X = [x_0 … x_{T−1}] (vkc.h: x = [q_B,
// q_M, q_O], n = vkc.num_dofs()) at uniform spacing dt, before it is stored
// or returned. Nothing here trusts the optimizer: every quantity is
// recomputed from the VKC model and the exact collision geometry.
//
// Checks, per waypoint t (and per segment t → t+1):
//  - kInvalidInput: X has n rows and T ≥ 1 columns, dt > 0 and finite, every
//    entry finite. Checked over the whole X first; waypoint = the first
//    column holding a NaN/inf (−1 for size or dt errors). Absurd
//    coordinates too, whatever check_limits says (engine/common/limits.h):
//    a DoF more than kMaxOutsideLimits (m or rad) beyond a finite limit, or
//    (a context with scene_bounds_W) the planar base more than
//    kMaxOutsideBounds m outside the scene's x/y extent. A pose 10⁶ m away
//    is not a motion to sweep through, and the sweep would take minutes.
//    And, found when the segment is reached: a segment t → t+1 whose motion
//    check would need more than kMaxMotionSubsteps poses (⌈B /
//    motion_resolution⌉, B the bound on any point's travel), waypoint t.
//  - kJointLimit: lower_i − tol ≤ x_t,i ≤ upper_i + tol (tol =
//    limit_tolerance, m or rad; continuous DoFs have no position limit).
//    magnitude = distance beyond the limit.
//  - kWorldCollision / kSelfCollision at the waypoint (ExactChecker::Check on
//    the collision geometry of the VKC: robot + object links).
//  - kChainDrift (kFixed) / kPlanarDrift (kPlanar), exactly as ChainDrift
//    (vkc/chain_constraint.h) defines them, with F the world-fixed link's
//    original frame and F* its target pose, at the object's root:
//      kFixed:  d = ‖p_WF(x_t) − p_WF*‖,  θ = ‖Log(R_WF*ᵀ R_WF(x_t))‖;
//      kPlanar: d = |p_WF,z − p*_WF,z|,   θ = ∠(R_WFᵀ e_z, R_WF*ᵀ e_z);
//      kFree:   d = θ = 0;
//    and at the grasp: d_G = how far the TCP is from the object's grasp
//    frame when the object stands where the constraint puts it (a root
//    rotation θ moves a handle a lever arm ℓ away by ≈ θ·ℓ), θ_G = θ.
//    Violation when d_G > max_position_drift (tested first: it is what an
//    independent FK of robot and object sees), d > max_position_drift, or
//    θ > max_rotation_drift (magnitude in m or rad).
//  - kVelocityLimit at t (0 ≤ t ≤ T−2): v_t = Δ(x_{t+1}, x_t)/dt, violation
//    when |v_t,i| > v_max,i · (1 + tol). Δ is the plain difference, wrapped
//    into (−π, π] for continuous DoFs (the base yaw). magnitude = |v_t,i|.
//  - kAccelerationLimit at t (1 ≤ t ≤ T−2): a_t = (Δ(x_{t+1}, x_t) −
//    Δ(x_t, x_{t−1}))/dt², violation when |a_t,i| > a_max,i · (1 + tol).
//  - kWorldCollision / kSelfCollision of the motion t → t+1:
//    ExactChecker::CheckMotion on the straight joint-space segment (the
//    continuous DoFs unwrapped to the short way), no robot point moving more
//    than motion_resolution between checked poses. Reported at t, and only
//    when x_t and x_{t+1} are both collision-free (a segment that ends in a
//    colliding waypoint is that waypoint's violation). magnitude = FCL's
//    penetration depth (m).
// The verdict is the FIRST violation in the order (waypoint, then within a
// waypoint: input, joint limit, world collision, self collision, drift,
// velocity, acceleration, motion collision). The drift maxima cover every
// waypoint whatever the verdict; the other checks stop at the first
// violation. Limits are ±∞ (unchecked) where a limit vector holds +∞.
//
// Collision model (MakeValidationContext), two checkers on the same VKC:
//  - world: every VKC link against the CollisionWorld, except (kFixed only)
//    the object's world-fixed link O' and the links rigidly attached to it
//    (fixed joints): the carcass stands where the scene put it, its contacts
//    with the wall or floor are not the robot's. Moving object parts (door,
//    drawer) and the grasped handle are checked against the world; under
//    kPlanar (a pushed chair) and kFree (a carried box) every object link is.
//  - self: robot–robot, robot–object and object–object link pairs, minus
//    the mask:
//      (a) robot–robot and object–object pairs that are adjacent (same rigid
//          body, or rigid bodies joined by one movable joint:
//          collision::AdjacentLinkMask of the VKC model, restricted to pairs
//          on the same side);
//      (a') robot–robot and object–object pairs that touch (exact FCL) in
//          EVERY one of always_colliding_samples seeded random
//          configurations: built into each other by the model (summit_franka:
//          panda_link5's joint-6 housing overlaps panda_link7's flange disc
//          in every configuration), as MoveIt's setup assistant and cuRobo's
//          self_collision_ignore lists treat them;
//      (b) THE GRASP RULE: robot–object pairs whose robot link is rigidly
//          attached to the end effector E (hand, fingers — they are locked)
//          and that touch at the grasp configuration: the object joints at
//          ValidationContextOptions::grasp_configuration (default: the
//          VKC's build-time object joint values). The relative pose of such
//          a pair depends on q_O only, so the touching set is found once,
//          exactly (FCL), before any trajectory. All other robot–object
//          pairs (forearm vs door, base vs carcass, hand vs carcass when not
//          touching at the grasp) are checked;
//      (c) ValidationContextOptions::ignore_pairs (by link name).
//  - floor (ValidationContextOptions::floor_elements, the world elements
//    that are the robot's support): checked, exactly and between samples as
//    the rest of the world, against every link the world check sees EXCEPT
//    the floor-resting links (FloorRestingLinks): the base body and wheels
//    stand on the floor by design (wheel-on-floor is tangent, and any
//    sub-millimetre placement error of a floor box would fail every
//    trajectory), and under kPlanar the pushed object's body (chair legs).
//    The arm, hand, fingers and every other object link (a door, a drawer,
//    a carried box) are checked against the floor.
//    Consequence: a gripper–object pair that touches at the grasp is never
//    reported later either (a known, documented blind spot).
//
// Cost: O(T · links) FK for the drift; collision O(T · (G·E + self pairs))
// FCL tests plus, per segment, N = ⌈B / motion_resolution⌉ ≤
// kMaxMotionSubsteps samples (exact_checker.h) per checker, in the order
// world, floor, self; after a contact at τ* the next checkers sweep only
// τ ≤ τ* (MotionCheckOptions::max_tau: a later contact could not be the
// first), so a cheap world contact spares most of the costly self sweep.
// A StopCondition is polled per waypoint and per segment (and in the drift
// pass): a stopped validation returns at once with stop_reason set and
// valid = false. Allocates (FCL). Thread safety: a ValidationContext is
// immutable; ValidateTrajectory may run concurrently on one context.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "engine/collision/exact_checker.h"
#include "engine/collision/self_collision.h"
#include "engine/common/stop.h"
#include "engine/kinematics/robot.h"
#include "engine/vkc/vkc.h"

namespace automoma::validate {

/// Thresholds of a validation. Defaults 1 mm / 0.01 rad, the thresholds
/// AutoMoMa's code recommends (its 1 cm / 0.05 rad default is a loose
/// setting that lets a handle slip 5 mm in the hand).
struct ValidationOptions {
  double max_position_drift =
      1e-3;  // m, chain closure drift d_G (at the grasp) and d (at the root)
  double max_rotation_drift = 0.01;  // rad, θ
  bool check_limits = true;          // position, velocity, acceleration limits
  bool check_collision = true;       // exact FCL, at waypoints and between them (CheckMotion)
  double motion_resolution = 0.01;   // m, for CheckMotion (> 0)
  double limit_tolerance =
      1e-6;  // slack: absolute on positions (m, rad), relative on velocity/acceleration
  /// 1 mm / 0.01 rad (the optimizer's success tolerances, trajopt.h): the
  /// defaults, named for callers that must not follow a change of default.
  static ValidationOptions Strict();
};

enum class ViolationKind {
  kNone,
  kInvalidInput,
  kChainDrift,
  kPlanarDrift,
  kJointLimit,
  kVelocityLimit,
  kAccelerationLimit,
  kWorldCollision,
  kSelfCollision,
};
/// "none", "invalid_input", "chain_drift", "planar_drift", "joint_limit",
/// "velocity_limit", "acceleration_limit", "world_collision", "self_collision".
std::string_view ViolationKindName(ViolationKind kind);

struct ValidationReport {
  bool valid = false;
  ViolationKind kind = ViolationKind::kNone;  // the first violation (kNone when valid)
  int waypoint = -1;  // its waypoint (motion between t and t+1: t); −1 when valid
  double magnitude =
      0.0;  // in the violation's unit: m (drift d, beyond-limit, penetration), rad, rad/s or m/s, ...
  int dof = -1;       // limit violations: the DoF index (its name is in `links` and the message)
  double tau = -1.0;  // motion collisions: first colliding τ ∈ (0, 1] of the segment; else −1
  std::vector<std::string> links;         // links / world elements / DoF involved
  double max_position_drift = 0.0;        // m, d at the object's root, over the whole trajectory
  double max_rotation_drift = 0.0;        // rad, θ, over the whole trajectory
  double max_grasp_position_drift = 0.0;  // m, d_G at the grasp, over the whole trajectory
  double max_grasp_rotation_drift = 0.0;  // rad, θ_G
  int num_waypoints = 0;
  bool world_collision_checked =
      false;  // false: no world checker in the context (or check_collision off)
  bool self_collision_checked = false;
  int poses_checked =
      0;  // configurations given to FCL (waypoints + CheckMotion samples, per checker)
  std::string
      message;  // human-readable: kind, waypoint, magnitude, links / DoF name, skipped checks
  /// Not kNone: the StopCondition fired before the verdict (valid = false,
  /// kind = kNone, `waypoint` = where it stopped); not a verdict on X.
  StopReason stop_reason = StopReason::kNone;
};

/// Constant, shareable across threads. Keeps a pointer to the VKC: the VKC
/// must outlive the context (`vkc_owner` may hold it).
struct ValidationContext {
  const Vkc* vkc = nullptr;
  std::shared_ptr<const Vkc> vkc_owner;  // optional
  Eigen::VectorXd velocity_limits;       // size n, > 0, may be +inf
  Eigen::VectorXd acceleration_limits;   // size n, > 0, may be +inf
  /// World checker (VKC links vs the CollisionWorld, no self pairs); null =>
  /// world collision checks skipped (the report says so).
  std::shared_ptr<const collision::ExactChecker> checker;
  /// Self checker (robot/object pairs under `self_mask`); null => skipped.
  std::shared_ptr<const collision::ExactChecker> self_checker;
  collision::LinkPairMask self_mask;              // num_links of vkc->model
  std::vector<std::string> world_excluded_links;  // O' and its rigid body (+ options)
  /// Robot–object pairs masked by the grasp rule, "robot_link|object_link".
  std::vector<std::string> grasp_pairs;
  /// Same-side pairs masked as always touching, "link_a|link_b".
  std::vector<std::string> always_colliding_pairs;
  /// Floor checker: the floor elements only, every world-checked link but
  /// the floor-resting ones; null when the world has no floor element (or
  /// no world). `checker` then holds the world without the floor.
  std::shared_ptr<const collision::ExactChecker> floor_checker;
  std::vector<std::string> floor_excused_links;  // model link names, sorted
  /// The scene's bounds (W), when validating in a scene: a waypoint whose
  /// planar base stands more than limits::kMaxOutsideBounds outside them is
  /// invalid input. Unset: no such check.
  std::optional<Eigen::AlignedBox3d> scene_bounds_W;
};

struct ValidationContextOptions {
  /// Extra links left out of the world check (model link names).
  std::vector<std::string> world_excluded_links;
  /// Extra self pairs to ignore (kUser), by model link name.
  std::vector<std::pair<std::string, std::string>> ignore_pairs;
  /// State (size n) whose q_O defines the grasp for the grasp rule; empty =
  /// the VKC's build-time object joint values.
  Eigen::VectorXd grasp_configuration;
  bool check_self = true;
  /// Names of world elements (CollisionWorld::elements[i].name) that are the
  /// floor: checked against every world-checked link except
  /// FloorRestingLinks(vkc) and floor_excused_links (see the header comment).
  /// Empty = no element is special (the floor, if present, is checked
  /// against every link: wheels tangent to its top pass, FCL does not count
  /// tangency).
  std::vector<std::string> floor_elements;
  /// Extra links excused from the floor (model link names).
  std::vector<std::string> floor_excused_links;
  /// The scene's bounds (W), copied to ValidationContext::scene_bounds_W.
  std::optional<Eigen::AlignedBox3d> scene_bounds_W;
  /// Rule (a'): random configurations (uniform within the limits; ±π / ±1 m
  /// where unbounded) for the always-touching test; 0 = off.
  int always_colliding_samples = 200;
  uint64_t always_colliding_seed = 0x5eed;
};

/// The links that rest on the floor by design: robot links whose path to
/// the model root crosses no movable joint other than the VKC's base DoFs
/// (the virtual planar base: base body, wheels, anything bolted to the
/// chassis), plus, under kPlanar (a pushed object sliding on the floor),
/// the object's world-fixed link O' and the links rigidly attached to it.
/// Under kFree (carried) no object link rests on the floor; under kFixed
/// O''s body is out of the world check anyway. Sorted names. O(links).
std::vector<std::string> FloorRestingLinks(const Vkc& vkc);

/// Limits: from `robot` (may be null) via MakeVkcDofVectors
/// (velocity and acceleration per robot DoF, object DoFs from the object
/// URDF), else the VKC model's URDF velocity limits and +∞ acceleration.
/// `world` may be null (no world checker). Errors: InvalidArgument (a VKC
/// base/arm DoF unknown to `robot`, bad grasp_configuration size, unknown
/// link names, a floor element that is not in `world`), and
/// ExactChecker::Create's errors (meshes).
absl::StatusOr<ValidationContext> MakeValidationContext(
    const Vkc& vkc, const RobotDescription* robot, const collision::CollisionWorld* world,
    const ValidationContextOptions& options = {});

/// Validates X (n × T, column t = x_t) at spacing dt (s). See the header
/// comment. Never fails: malformed input is a kInvalidInput verdict; a
/// fired `stop` (the caller's deadline or cancel) returns early with
/// ValidationReport::stop_reason set.
ValidationReport ValidateTrajectory(const ValidationContext& ctx, const Eigen::MatrixXd& X,
                                    double dt, const ValidationOptions& options = {},
                                    const StopCondition& stop = {});

/// The checks of ValidateTrajectory at ONE configuration x (size n), by the
/// same code (a one-column trajectory with the drift and rate checks off):
/// invalid input (size, non-finite, absurd coordinates), joint position
/// limits (check_limits), then world, floor (its excused links) and self
/// under the mask (check_collision). valid = free and within limits;
/// otherwise the first violation as ValidateTrajectory reports it (waypoint
/// 0). No velocity/acceleration, no chain drift (drift maxima stay 0).
/// `data` is scratch for FK: a Data of ctx.vkc->model (another model's is
/// kInvalidInput). Never fails. Thread safety: concurrent calls on one
/// context are fine, each with its own `data`.
ValidationReport ValidateState(const ValidationContext& ctx, const Eigen::VectorXd& x, Data& data,
                               const ValidationOptions& options = {});

/// The same checks on the straight segment x0 → x1, exactly as
/// ValidateTrajectory checks two consecutive waypoints (a two-column
/// trajectory, drift and rates off), in its order: limits and collision at
/// x0 (waypoint 0), the motion x0 → x1 when both ends are free (waypoint 0,
/// `tau` set; continuous DoFs unwrapped to the short way; no robot point
/// moves more than options.motion_resolution between checked poses; more
/// than kMaxMotionSubsteps poses is kInvalidInput), then limits and
/// collision at x1 (waypoint 1; when x1 collides the motion is not checked).
/// Position limits at the endpoints only: a segment between in-limit points
/// stays within the box.
ValidationReport ValidateSegment(const ValidationContext& ctx, const Eigen::VectorXd& x0,
                                 const Eigen::VectorXd& x1, Data& data,
                                 const ValidationOptions& options = {});

/// Robot link pairs whose collision geometry touches (exact FCL) in the
/// robot's retract pose (its home; the URDF zero clamped into the limits
/// when none is configured), other than adjacent pairs and the robot's own
/// self_collision_ignore. A third-party robot's meshes are often built into
/// each other there (PR2's shoulder pan vs upper arm: 13 mm); such pairs can
/// never be separated by planning, so the planner excuses them (with
/// RobotDescription::excuse_home_pose_contacts) and the server warns with
/// their names. Sorted, each pair (a, b) with a < b. Cost: one FCL self
/// check per touching pair.
absl::StatusOr<std::vector<std::pair<std::string, std::string>>> HomePoseContacts(
    const RobotDescription& robot);

/// HomePoseContacts once, at load: stores them in robot.home_pose_contacts
/// (so planning contexts need not look again) and appends one warning per
/// pair to robot.warnings, saying whether it is excused
/// (RobotDescription::excuse_home_pose_contacts).
absl::Status FindHomePoseContacts(RobotDescription& robot);

}  // namespace automoma::validate
