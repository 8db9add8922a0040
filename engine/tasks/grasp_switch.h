#pragma once
// Grasp switching (paper §IV-C d): when no single grasp carries the
// object joints from φ_0 to φ_T, split at φ_mid and plan
//   segment A: grasp A, φ_0 → φ_mid   (PlanTasks on A's context)
//   transition: release – move – regrasp, the object held still at φ_mid
//   segment B: grasp B, φ_mid → φ_T   (PlanTasks on B's context)
// and splice the three into one trajectory with a grasp schedule.
//
// Every per-grasp context must share the state layout x = [q_B, q_M, q_O]
// (same DoF names, same object-DoF signs: the same robot and object, grasps
// on the same handle link), so a column means the same thing in A and B.
//
// Split search. φ_mid = φ_0 + f · (φ_T − φ_0) for f in
// GraspSwitchOptions::split_fractions, in order (midpoint first). For each
// φ_mid: segment A is planned for every grasp, then segment B for every
// grasp; pairs (A, B), A ≠ B, both successful, are tried in index order
// (A outer) until a transition succeeds. φ_0 / φ_T come from the item's
// start_object / goal_object (start_state / goal_state: their q_O).
//
// Transition (robot joints only), built from free_hand_motion.h: the
// free-hand VKC (BuildFreeHandVkc: the robot alone, ChainConstraint::kFree,
// no object DoFs), so the hand is free to leave the handle, in the
// free-hand world (BuildFreeHandContext) = the caller's scene (or free
// space) PLUS the manipulated object as a static scene element at φ_mid
// (original convention via VkcToObjectValues). The motion has three pieces:
//  1. retreat: StraightTcpRetreat from the end of A — the TCP along its own
//     −z (back out of the handle; z = approach direction) by
//     retreat_distance, cosine profile, K = retreat_steps pose IK solves
//     (strict 1 mm / 0.01 rad), a joint step above max_ik_step (any DoF,
//     rad or m) is a failure (a branch flip);
//  2. move: PlanFreeHandMove (trajopt kConfiguration with the context's
//     world, swept and self collision terms) from the end of the retreat to
//     the start of B's approach;
//  3. approach: B's retreat (computed from B's first configuration), reversed.
// Each piece is time scaled, resampled and validated on its own
// (ScaleAndValidatePiece; clamped cubic spline: each starts and ends at
// rest) at the segments' sample spacing.
//
// THE TOUCH RULE (exact check; free_hand_motion.h). The move piece is
// validated strictly against the full world (static object included). The
// retreat/approach pieces are validated with PieceRule::kGripperMayTouch:
// the gripper links — the robot links rigid with the TCP (hand, fingers) —
// may touch the OBJECT only (left out of the full world check, and checked
// against the world without the object): during the straight
// retreat/approach of retreat_distance the gripper may touch the handle it
// is leaving/taking (fitted fingers around a bar); the arm, base, self
// pairs, limits and velocities are still checked there, and from the
// retreat end on everything is checked.
//
// Verdict: segments A and B as validated by PlanTasks with their own VKC's
// validator (the options' ValidationOptions); transition as above; the
// spliced plan is kSuccess only when all three pass.
//
// Spliced trajectory (PlanResult::waypoints, n × T, spacing dt = the
// segments' sample_dt): A's samples, then the transition's (q_O held at
// φ_mid), then B's; shared end points are kept once. grasp_schedule[t] =
// grasp A for t < switch_index, grasp B from switch_index on (the
// transition is executed with A's VKC pinned at φ_mid: the robot part only).
//
// Budgets: PlanOptions apply to every PlanTasks call (time_budget_s per
// call); the caller's StopCondition also stops the transition's trajopt
// and the search.
//
// Cost: per φ_mid candidate up to 2·K PlanTasks calls (K grasps), per
// tried pair one free-hand context (ESDF of the object at φ_mid, sphere
// fitting of the robot), 2·retreat_steps small IK solves and one trajopt.

#include <Eigen/Core>
#include <atomic>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "engine/objects/object_config.h"
#include "engine/scene/scene.h"
#include "engine/tasks/free_hand_motion.h"
#include "engine/tasks/planner.h"

namespace automoma::tasks {

/// The manipulated object and its world, for the transition's collision
/// world.
struct GraspSwitchWorld {
  std::shared_ptr<const ObjectDescription> object;
  /// World pose of the object's ROOT frame (the static element's placement
  /// in the transition world, free_hand_motion.h). Equals the contexts'
  /// VkcTask::X_WO (the world-fixed link's pose) only when the fixed
  /// link is the root; callers with another fixed link convert it.
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  /// The rest of the world; null = free space. When it holds an element
  /// named object_element, that element is replaced by the object at φ_mid.
  const SceneDescription* scene = nullptr;
  std::string object_element;
};

struct GraspSwitchOptions {
  /// φ_mid = φ_0 + f (φ_T − φ_0), tried in this order; each f in (0, 1).
  std::vector<double> split_fractions = {0.5, 2.0 / 3.0, 1.0 / 3.0, 0.6, 0.4, 0.75, 0.25};
  /// Try each grasp alone on φ_0 → φ_T first (a success is returned with a
  /// constant schedule and switch_index = −1).
  bool try_single_grasp = true;
  double retreat_distance = 0.08;  // m, along the TCP's −z
  int retreat_steps = 8;           // K ≥ 1
  double max_ik_step = 0.25;       // rad or m, per DoF between retreat steps
  int transition_waypoints = 32;   // trajopt waypoints of the move piece (≥ 3)
  int max_transitions = 8;         // transition attempts over the whole search
  /// The free-hand world of the transition (ESDF at 3 cm, spheres,
  /// collision terms; the world box in free space).
  FreeHandContextOptions transition_world;
};

struct GraspSwitchResult {
  /// The spliced plan: waypoints (n × T at dt), validation (the first failing
  /// part's report, else the transition's), grasp_schedule, timings summed.
  PlanResult plan;
  int grasp_a = -1, grasp_b = -1;  // indices into the contexts
  Eigen::VectorXd object_mid;      // φ_mid (VKC convention)
  /// Columns of plan.waypoints: segment A = [0, transition_begin], the
  /// transition = [transition_begin, switch_index], B = [switch_index, T).
  int transition_begin = -1;
  int switch_index = -1;
  PlanResult segment_a, segment_b;                   // as PlanTasks returned them
  validate::ValidationReport transition_validation;  // the worst (first failing) of its pieces
  /// The free-hand context of the chosen transition (its world holds the
  /// object at φ_mid); states are the robot part x.head(n − m).
  std::shared_ptr<const PlanningContext> transition_context;
  /// The retreat/approach also pass the FULL world check (the touch rule
  /// was not needed): the gripper touched nothing anywhere.
  bool transition_touch_free = false;
  /// Wall time (s) spent building free-hand worlds and planning transitions
  /// (the PlanTasks calls are in plan.timings).
  double transition_world_s = 0.0, transition_s = 0.0;
  int splits_tried = 0;
  /// One line per split candidate and per transition attempt (statuses), for diagnostics.
  std::vector<std::string> attempts;
  int transitions_tried = 0;
};

/// Plans `item` with one grasp or a switch between two (header comment).
/// Outcomes are in result.plan.status (kSuccess, or the last failure met);
/// errors: InvalidArgument for an empty/null/mismatched context list, an
/// item without start/goal, a bad option; and those of building the
/// free-hand context.
absl::StatusOr<GraspSwitchResult> PlanWithGraspSwitch(
    std::span<const PlanningContext* const> per_grasp_contexts, const PlanItem& item,
    const GraspSwitchWorld& world, const PlanOptions& options,
    const GraspSwitchOptions& switch_options = {}, const StopCondition& stop = {});

}  // namespace automoma::tasks
