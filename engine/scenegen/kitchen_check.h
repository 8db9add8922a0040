#pragma once
// Validity checks and measurements of a kitchen scene and its task targets,
// all on world-frame axis-aligned boxes (AABBs) from ElementBounds. Used by
// the generator (retry when a layout has problems) and by the tests.
//
// Frames: W has z up, the floor top at z = 0 (configs/scenes/*.yaml). Object
// roots O sit at the carcass bottom-back-centre with x out of the front
// (configs/objects/*.urdf).
//
// Checks (a problem each, naming the elements):
//   overlap      two elements' AABBs intersect with more than
//                `contact_tolerance` in every axis. Touching (a cabinet on a
//                counter, a cabinet against a wall, clutter on a worktop) is
//                contact, not overlap.
//   bounds       an element's AABB leaves the scene bounds.
//   target       the target's element is missing, not an object, or lacks
//                the joint.
//   approach     the target's approach region (a floor box for the robot
//                base, z in [0, base_clearance]) is smaller than the robot
//                footprint + 2 margins, leaves the floor, or overlaps an
//                element other than the target.
//   sweep        the swept volume of the target's moving links (the task
//                joint from its lower to its upper limit, SweptBounds)
//                overlaps an element other than the target.
//   connectivity the approach regions do not all lie in one connected piece of
//                the floor the base can drive on: a grid (grid_resolution)
//                over the floor whose cells are more than passage_width / 2
//                (xy) from every element reaching below base_clearance;
//                4-neighbour flood fill from the first target's region centre.
//   reach        a wall-cabinet target's handle is outside
//                [handle_min_z, handle_max_z] or farther than
//                `handle_max_setback` (horizontally, along the object's x)
//                behind the near edge of its approach region; or, with
//                `reach_robot` given, one of its grasps cannot be reached
//                (GraspReachOf): for every grasp g and every task joint value
//                q in `reach_joint_values` (the job's start and goal: closed
//                and open door, the handle moves), the VKC IK of the robot
//                must close the chain X_WO · X_O_handle(q) · X_HG(g)
//                with the base inside the approach region, the object raised
//                by `reach_height_margin` (reach to spare).
// Cost: O(E² + T·(E + samples·L) + cells·E) for E elements, T targets, L
// object links, plus per door target grasps × joint values IK solves of at
// most `reach_seeds` seeds each (~ms each; measured in
// tests/scenegen/kitchen_reach_test.cc).

#include <Eigen/Geometry>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "engine/kinematics/robot.h"
#include "engine/scene/scene.h"

namespace automoma {

enum class KitchenTaskKind { kDoor, kDrawer, kDishwasher, kFridge };
std::string_view KitchenTaskKindName(KitchenTaskKind kind);

/// One task of a kitchen: an articulated object element to open.
struct KitchenTarget {
  std::string element;        // scene element name (an object element)
  std::string object_config;  // the config path as written in the scene YAML
  KitchenTaskKind kind = KitchenTaskKind::kDoor;
  std::string joint;  // the task joint (opened from lower to upper limit)
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();  // object root O in W
  /// Free floor for the robot base in front of the object, W, m:
  /// z in [0, base_clearance]; x/y cover footprint + margins.
  Eigen::AlignedBox3d approach_region;
};

struct KitchenCheckOptions {
  double contact_tolerance = 1e-4;  // m
  int sweep_samples = 48;           // joint samples over [lower, upper] (≥ 2)
  double sweep_padding = 0.001;     // m added on every side of a swept AABB (> the sampling error)
  Eigen::Vector2d robot_footprint{0.72, 0.61};  // summit_franka base, m (length, width)
  double footprint_margin = 0.10;               // m on each side of the footprint
  double base_clearance = 0.40;                 // m: top of the base (0.38) + margin
  double passage_width = 0.70;                  // m: base width (0.61) + margin, for connectivity
  double grid_resolution = 0.05;                // m, connectivity grid
  // Reach of summit_franka to a wall-cabinet door handle with the front
  // grasps, measured by VKC IK with the base held at the approach region's
  // near edge (tests/scenegen/kitchen_reach_test.cc): over a counter with the
  // handle 0.21–0.28 m behind that edge, handle heights up to 1.40 m succeed
  // for 19–25 of 25 (grasp, base pose) pairs, 1.45 m for 13–15, 1.50 m for
  // 4–9, 1.55 m for 0–2. The range keeps the cabinet bottom (handle − 0.12 m)
  // at 1.24–1.35 m, in the object's documented 1.3–1.4 m band or just below.
  double handle_min_z = 1.36;  // m above the floor
  double handle_max_z = 1.47;
  double handle_max_setback = 0.30;  // m from the approach region's near edge
  // Grasp reach by the robot's own kinematics (GraspReachOf), for door
  // targets; skipped when reach_robot is null. A necessary condition for the
  // planner's collision-aware IK: the arm may still hit the scene (the
  // planner's business), but a TCP pose no free-arm IK can close with the
  // base on the approach floor is out of reach for any planner.
  const RobotDescription* reach_robot = nullptr;  // not owned; summit_franka for the generator
  std::vector<std::string> reach_grasps;          // grasp names; empty = every grasp of the object
  /// Task joint values checked (rad or m of the target's joint): the paper
  /// job's open_door start and goal (configs/jobs/paper_kitchens.yaml).
  std::vector<double> reach_joint_values = {0.0, 1.2};
  /// The base may turn this far either way from facing the object (its
  /// footprint, rotated, stays inside the approach region).
  double reach_yaw_range = 0.35;  // rad
  /// The TCP is checked this much higher than it is: the planner's
  /// collision-aware IK needs the arm a little short of full stretch.
  /// Measured with the paper and default jobs (front_upper, door closed; TCP
  /// heights at 1 cm resolution): over a 0.60 m counter free-arm IK reaches
  /// up to 1.48 m and the planner plans 1.46 m (kitchen_level3, 4/4) but not
  /// 1.48 m (old kitchen_level6, 0/4); over kitchen_basic's 0.67 m run free-arm
  /// IK reaches 1.46 m and the planner plans 1.45 m (4/4), 1.47 m only 1/4 and
  /// 1.52 m 0/4. 0.01 m accepts every 4/4 case and rejects the others
  /// (tests/scenegen/kitchen_reach_test.cc: ScanOfFrontUpperHeights,
  /// KitchenBasicWallCabinetGrasps).
  double reach_height_margin = 0.01;  // m
  int reach_seeds = 32;            // IK seeds per (grasp, joint value); stops at the first success
  uint64_t reach_random_seed = 7;  // IK seed stream (deterministic)
};

/// One (grasp, task joint value) of a target, as the reach rule sees it.
struct GraspReach {
  std::string grasp;
  double joint_value = 0.0;  // the target's joint
  /// TCP position in W: X_WO · X_O_handle(q) · X_HG (FK of the object).
  Eigen::Vector3d p_W_tcp = Eigen::Vector3d::Zero();
  bool reached = false;  // the VKC IK closed the chain with the base in the approach region
  int seeds_tried = 0;
  /// The IK solution's robot joints (robot.model DoF order; base_x, base_y,
  /// base_yaw first), empty when not reached. Its TCP sits at p_W_tcp raised
  /// by reach_height_margin.
  Eigen::VectorXd q_robot;
};

/// The reach of every grasp of `target` (options.reach_grasps, empty = the
/// object's) at every options.reach_joint_values, by VKC IK of `robot`
/// (BuildVkc + SolveVkcIk, default tolerances 5 mm / 0.05 rad, arm-scene
/// collisions ignored): the other object joints at the element's values, the
/// base bounded to the approach region shrunk by the rotated footprint's half
/// extents (yaw within ±reach_yaw_range of facing −x_O), the arm within its
/// limits. Deterministic (one thread, reach_random_seed). NotFound /
/// InvalidArgument as SweptBounds, or for an unknown grasp name, a joint value
/// outside the limits, or an approach region too small for the footprint.
absl::StatusOr<std::vector<GraspReach>> GraspReachOf(const SceneDescription& scene,
                                                     const KitchenTarget& target,
                                                     const RobotDescription& robot,
                                                     const KitchenCheckOptions& options);

struct KitchenProblem {
  enum class Kind { kOverlap, kBounds, kTarget, kApproach, kSweep, kReach, kConnectivity };
  Kind kind;
  std::string element;  // the element (or target element) concerned
  std::string other;    // the other element, "" when none
  std::string message;
};
std::string_view KitchenProblemKindName(KitchenProblem::Kind kind);

/// Every problem of `scene` with `targets` (empty = a valid kitchen). The
/// floor is the union of the xy AABBs of the elements tagged `floor`.
std::vector<KitchenProblem> CheckKitchen(const SceneDescription& scene,
                                         std::span<const KitchenTarget> targets,
                                         const KitchenCheckOptions& options = {});

/// AABB in W of the links of object element `element` that move with
/// `joint` (its child link and everything below it), unioned over `samples`
/// evenly spaced joint values from the lower to the upper limit; the other
/// joints stay at the element's values. The AABB of a rotating panel peaks
/// between samples by at most r·(1 − cos(Δ/2)) for radius r and step Δ
/// (0.15 mm for the fridge door at 48 samples). NotFound: no such element;
/// InvalidArgument: not an object, unknown joint or joint without limits.
absl::StatusOr<Eigen::AlignedBox3d> SweptBounds(const SceneDescription& scene,
                                                const std::string& element,
                                                const std::string& joint, int samples = 48);

/// The handle position of a target in W (the object's handle link origin at
/// the element's joint values). NotFound / InvalidArgument as SweptBounds.
absl::StatusOr<Eigen::Vector3d> HandlePosition(const SceneDescription& scene,
                                               const std::string& element);

/// Free floor area, m²: cells of a `resolution` grid over the union of the
/// xy AABBs of `floor`-tagged elements whose centre is under no other
/// element that reaches below `base_clearance` (AABB min z). O(cells · E).
double FreeFloorArea(const SceneDescription& scene, double base_clearance = 0.40,
                     double resolution = 0.05);

/// True when a and b overlap by more than `tolerance` in every axis.
bool BoxesOverlap(const Eigen::AlignedBox3d& a, const Eigen::AlignedBox3d& b, double tolerance);

}  // namespace automoma
