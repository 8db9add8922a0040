#pragma once
// Batched inverse kinematics (DESIGN.md §3, steps 1–2): many seeds per goal,
// solved by bounded Levenberg–Marquardt, then reduced to unique and clustered
// solutions. Pose goals on a robot Model, and VKC goals (object joints at φ
// with the chain closed) on a Vkc.
//
// Frames (kinematic_tree.h notation): W world (the model's root frame for
// SolveIk; the VKC's world for SolveVkcIk, where the robot root sits at
// vkc.X_W_robot_root); L a link; T a tool frame fixed on L (X_LT, e.g. a TCP
// offset); T* the target frame (X_WT*).
//
// Goal residual. For each pose target with mask m = [m_x, m_y, m_z, m_rx,
// m_ry, m_rz] (constrained components, in T*):
//   position rows   e_p,i = (R_WT*ᵀ (p_WT(x) − p_WT*))_i  for m_i set   (m)
//   rotation rows, by the number of rotation flags set:
//     3 (full):      e_R = Log(R_WT*ᵀ R_WT(x))  ∈ R³                    (rad)
//                    ∂e_R/∂x = J_r⁻¹(e_R) R_WTᵀ J_ω (so3.h)
//     2 (axis k of T* free, e.g. yaw-free about z):
//                    e_R = R_WT*ᵀ R_WT(x) e_k − e_k ∈ R³  (‖e_R‖ = 2 sin(θ/2),
//                    θ = angle between the tool's and the target's axis k;
//                    zero iff they coincide, so rotation about k is free)
//                    ∂e_R/∂x = −R_WT*ᵀ [R_WT e_k]× J_ω
//     0:             no rotation rows (position-only)
//     1:             rejected (INVALID): one constrained rotation axis does not
//                    define a set of orientations.
//   J_v, J_ω: the linear and angular rows of the world PointJacobian at T.
// VKC goals add h_chain(x) (chain_constraint.h: 6 rows for doors and drawers,
// 3 for planar, 0 for free) and hold the object joints at φ.
// Rotation rows (pose and chain) are multiplied by
// IkOptions::orientation_weight (m/rad) so that 1 rad weighs like that many
// metres. Extra cost terms (ik_cost.h) append their rows.
//
// Errors reported per solution: position_error = max over targets (and the
// chain) of ‖masked e_p‖ (chain: ‖p_WF − p_WF*‖, planar: |Δz|); rotation_error
// = max of θ (full: ‖Log‖, axis: the angle between axes; chain: ‖Log‖,
// planar: ‖(roll, pitch) rows‖). A seed succeeds when both are within
// IkOptions::tolerance, every extra term's max |r| ≤ its tolerance(), and
// x ∈ [lower, upper] (always true: iterates are kept inside the box).
//
// Solver (per seed; the same code would be one CUDA thread per seed): LM on
// F(x) = ½‖r(x)‖² over the free DoFs, step
//   (JᵀJ + λ D) δ = −Jᵀ r,   D = diag(w²)  (w: IkOptions::joint_weights,
//                                            heavier DoFs move less),
// Nielsen's damping update on the gain ratio ρ = (F(x) − F(x+δ)) /
// (predicted decrease), joint limits by projection with an active set
// (bounded DoFs whose gradient points out of the box are held for the step;
// JointLimitMode), an optional damped null-space pull toward a retract
// configuration (applied after accepted steps only, with the projector
// (JᵀJ + εD)⁻¹ εD; see IkOptions::retract_gain), and early termination:
// converged when the errors are below tolerance × convergence_fraction,
// abandoned when stalled (no relative decrease of F for stall_iterations
// iterations, or λ beyond its cap) or out of iterations. Continuous joints are
// unbounded while solving and wrapped into (−π, π] in the output.
// Cost per iteration: one ForwardKinematics + residuals (O(links)), on
// accepted steps one Jacobian per target (O(depth · DoF)), O(rows · DoF²)
// for JᵀJ and O(DoF³) for the Cholesky solve; no allocation.
//
// Seeds of goal g, index s = 0 .. num_seeds−1, drawn from a private random
// stream keyed by (IkOptions::random_seed, g, s): first the goal's given
// seeds (projected into the limits), then perturbations of them (Gaussian,
// σ_i = seed_perturbation / w_i), then uniform samples in [lower, upper]
// (continuous joints in [−π, π]; an infinite bound of another joint is
// replaced by ±unbounded_sampling_range). Fixed DoFs always start at φ.
//
// Batching and determinism. Seeds are grouped in waves of seeds_per_wave
// (wave w of goal g holds seeds [w·S, (w+1)·S)); a wave stops early once it
// alone holds enough_solutions unique solutions. Work items (w, g) are taken
// in wave-major order (all goals' wave 0 first) by num_threads threads; a
// goal's result is made from its waves 0..w* in order, w* the first wave at
// which the accumulated unique count reaches enough_solutions (later waves
// that ran concurrently are discarded). Every wave depends only on its inputs,
// so results are bitwise identical for any thread count, unless a time
// budget, deadline or cancellation stops the solve.
//
// Uniqueness and clustering (ik_cluster.h): successful seeds, in seed order,
// are kept when their weighted joint distance to every kept one exceeds
// unique_distance; with max_clusters = K > 0 and more unique solutions than
// K, k-means++ on the same distance picks K clusters and each returns its
// member nearest to the cluster centroid.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "engine/common/stop.h"
#include "engine/ik/ik_cost.h"
#include "engine/kinematics/model.h"
#include "engine/vkc/vkc.h"

namespace automoma {

/// Constrained components [x, y, z, rx, ry, rz] of a pose target, in T*.
using PoseMask = std::array<bool, 6>;
inline constexpr PoseMask kFullPose = {true, true, true, true, true, true};
inline constexpr PoseMask kPositionOnly = {true, true, true, false, false, false};
/// Full position, rotation about T*'s axis `axis` (0 x, 1 y, 2 z) free.
constexpr PoseMask FreeRotationAbout(int axis) {
  PoseMask m = kFullPose;
  m[3 + axis] = false;
  return m;
}

/// Tool frame T on `link` should reach X_WT (components per `mask`).
struct PoseTarget {
  int link = -1;                                           // index in the model
  Eigen::Isometry3d X_LT = Eigen::Isometry3d::Identity();  // T in L
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();  // target T* in W
  PoseMask mask = kFullPose;
};

/// One IK goal. For SolveIk at least one pose target; for SolveVkcIk the
/// chain closure is implied and `poses` may be empty.
struct IkGoal {
  std::vector<PoseTarget> poses;
  /// DoFs held at a value (bounds lower = upper = value, removed from the
  /// step): (dof index, rad or m). The VKC object joints at φ.
  std::vector<std::pair<int, double>> fixed_dofs;
  /// Optional seed configurations, num_dofs × k (one per column).
  Eigen::MatrixXd seeds;
  /// Key of this goal's random streams (seeds, clustering) in place of its
  /// index in the call; -1 = the index. A caller that solves goals of several
  /// requests in one call (the server's dynamic batching) sets it to the
  /// goal's index in its own request, so results do not depend on the batch.
  int stream_index = -1;
};

/// Success tolerances.
struct IkTolerance {
  double position = 5e-3;  // m
  double rotation = 0.05;  // rad
  static constexpr IkTolerance Default() { return {}; }
  static constexpr IkTolerance Strict() { return {1e-3, 0.01}; }
};

/// How the LM step respects joint limits (measured in bench/RESULTS.md).
enum class JointLimitMode {
  kActiveSet,  // hold bounded DoFs whose gradient points outward, solve, project
  kProject,    // solve unconstrained, project x + δ onto the box
};

struct IkOptions {
  IkTolerance tolerance;
  // ---- Seeds and budgets.
  int num_seeds = 64;        // seeds per goal, given seeds and perturbations included (≥ 1)
  int seeds_per_wave = 8;    // work-item size (≥ 1)
  int enough_solutions = 1;  // unique solutions after which a goal stops; 0 = run every seed
  int max_iterations = 100;  // LM iterations per seed (≥ 1)
  double time_budget_s = std::numeric_limits<double>::infinity();  // whole call, wall clock
  int num_threads = 1;  // 0 = std::thread::hardware_concurrency()
  uint64_t random_seed = 0;
  int perturbations_per_seed = 3;         // perturbed copies of each given seed
  double seed_perturbation = 0.1;         // σ of the perturbations (rad or m, divided by w_i)
  double unbounded_sampling_range = 1.0;  // m or rad, for infinite non-continuous bounds
  // ---- Problem scaling.
  Eigen::VectorXd joint_weights;    // w (> 0), size num_dofs; empty = 1
  double orientation_weight = 0.1;  // m/rad, on rotation rows
  /// Null-space pull toward retract_config: after an accepted step the next
  /// step adds P_ε δ₀ with δ₀ = −retract_gain · (x − x_retract); 0 = off.
  Eigen::VectorXd retract_config;  // size num_dofs, or empty (no pull)
  double retract_gain = 0.0;       // in [0, 1]
  JointLimitMode limit_mode = JointLimitMode::kActiveSet;
  // ---- LM internals.
  double initial_damping = 0.1;       // λ₀ = this · max_i (JᵀJ)_ii / D_ii
  double convergence_fraction = 0.1;  // stop a seed at errors ≤ this × tolerance
  int stall_iterations = 5;           // abandon after this many iterations without
  double stall_decrease = 1e-2;       //   a relative decrease of F above this
  // ---- Extra costs (collision, ...), applied to every goal.
  std::vector<std::shared_ptr<const IkCostTerm>> costs;
  // ---- Output.
  double unique_distance = 0.05;  // weighted joint distance (rad-like units)
  int max_clusters = 0;           // K; 0 = every unique solution
  uint64_t cluster_seed = 1;      // k-means++ stream (combined with the goal index)
};

enum class IkOutcome {
  kSuccess,    // at least one solution
  kIkFail,     // every seed was tried, none succeeded
  kTimedOut,   // the time budget or deadline stopped it before any solution
  kCancelled,  // cancelled before any solution
  kInvalid,    // the goal is malformed (IkResult::message says why)
};
std::string_view IkOutcomeName(IkOutcome outcome);

struct IkSolution {
  Eigen::VectorXd q;            // num_dofs; continuous DoFs in (−π, π]
  double position_error = 0.0;  // m (see the header comment)
  double rotation_error = 0.0;  // rad
  double cost = 0.0;            // ½ Σ_k ‖r_k‖² of the extra terms
  int seed_index = -1;
  int iterations = 0;
  double time_s = 0.0;   // this seed's solve time
  int cluster_size = 1;  // unique solutions it stands for
};

struct IkResult {
  IkOutcome outcome = IkOutcome::kIkFail;
  std::string message;                // why kInvalid; empty otherwise
  std::vector<IkSolution> solutions;  // unique (clustered when max_clusters > 0), in seed order
  int seeds_tried = 0;                // in the accepted waves
  int num_converged = 0;              // successful seeds in the accepted waves
  int num_unique = 0;                 // before clustering
  bool interrupted = false;           // time budget, deadline or cancel cut it short
  double solve_time_s = 0.0;          // compute time spent on this goal (all threads)
};

/// Checks options against the model: sizes of joint_weights /
/// retract_config, positivity, ranges. InvalidArgument naming the field.
absl::Status ValidateIkOptions(const Model& model, const IkOptions& options);

/// Pose IK: one result per goal, in goal order. Errors (the whole call):
/// InvalidArgument for bad options. A malformed goal (link out of range,
/// no target, non-finite pose, bad mask, seed size, fixed DoF out of range
/// or outside its limits) gives IkOutcome::kInvalid for that goal only.
absl::StatusOr<std::vector<IkResult>> SolveIk(const Model& model, std::span<const IkGoal> goals,
                                              const IkOptions& options,
                                              const StopCondition& stop = {});

/// VKC IK on vkc.model: every goal closes the chain (h_chain = 0) in
/// addition to its pose targets and fixed DoFs (MakeVkcGoal fixes the object
/// joints at φ). Same errors and outcomes as SolveIk.
absl::StatusOr<std::vector<IkResult>> SolveVkcIk(const Vkc& vkc, std::span<const IkGoal> goals,
                                                 const IkOptions& options,
                                                 const StopCondition& stop = {});

/// The VKC goal "object joints at q_O with the chain closed": fixed_dofs =
/// the object DoFs at q_O (VKC convention, size vkc.num_object_dofs).
/// InvalidArgument on size mismatch, non-finite or out-of-limits values.
absl::StatusOr<IkGoal> MakeVkcGoal(const Vkc& vkc, const Eigen::VectorXd& q_O);
/// The same from original-convention values by joint name (ObjectValuesToVkc).
absl::StatusOr<IkGoal> MakeVkcGoal(const Vkc& vkc,
                                   const std::map<std::string, double>& object_values);

/// A per-DoF vector of the VKC (weights, retract) from one of the robot
/// model: base and arm DoFs by name from `robot_values` (size
/// robot.num_dofs), object DoFs = object_value. InvalidArgument when a VKC
/// base/arm DoF is not a DoF of `robot` or the size differs.
absl::StatusOr<Eigen::VectorXd> RobotVectorToVkc(const Vkc& vkc, const Model& robot,
                                                 const Eigen::VectorXd& robot_values,
                                                 double object_value);

}  // namespace automoma
