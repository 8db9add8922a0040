#pragma once
// Whole-body trajectory optimization on a VKC (DESIGN.md §3, eqs. 1–7).
// Many problems per call, several seeds per problem, threads
// across problems; deterministic for a seed whatever the thread count.
//
// Decision variables. X = [x_0 … x_{T−1}], x_t ∈ Rⁿ the VKC state
// (vkc.h: x = [q_B, q_M, q_O], n = vkc.num_dofs()), uniform spacing dt (s).
// x_0 = the start (fixed). The goal (TrajoptProblem::goal_type):
//   kConfiguration  x_{T−1} = goal (fixed; e.g. from VKC IK);
//   kObjectJoints   q_O(x_{T−1}) = goal_object, imposed EXACTLY as the
//                   bounds lower = upper of those DoFs at the last waypoint
//                   (eq. 3 with ξ_goal = 0); the robot part of x_{T−1} is free;
//   kFree           x_{T−1} free; the goal is whatever extra terms say
//                   (e.g. an object pose term for relocation).
// Continuous DoFs (base yaw) of a fixed goal are unwrapped to the value
// nearest the start (same configuration, shortest turn).
//
// Objective, F(X) = ½ Σ ‖r‖² over the residual terms of residual_term.h:
//   eq. (7):  r^v_t = √c_v · w ⊙ ẋ_t,   r^a_t = √c_a · w ⊙ (ẋ_t − ẋ_{t−1}),
//             ẋ_t = (x_{t+1} − x_t)/dt, plus (rest_at_ends) the rows
//             √c_a·w⊙ẋ_0 and √c_a·w⊙ẋ_{T−2} (the robot starts and stops at rest);
//   eq. (2):  r^c_t = W_c · S · h_chain(x_t) at every waypoint (a heavily
//             weighted penalty; S weighs rotation rows by ρ m/rad);
//   eq. (4):  lower ≤ x_t ≤ upper as BOUNDS (projection + active set in
//             the solver, never violated by any iterate);
//   eqs. (5, 6): hinge penalties W_l·max(0, |ẋ_t,i| − m·v_max,i) and the
//             same on ẍ_t — soft at the optimizer's dt; the time scaling
//             below makes the limits hold exactly;
//   collision and anything else: extra ResidualTerms (TrajoptOptions::terms
//             for every problem, TrajoptProblem::terms per problem), each
//             touching ≤ 3 consecutive waypoints.
// w = joint_weights (RobotDescription::joint_weights mapped to the VKC
// DoFs; object DoFs weigh object_weight). Every term touches ≤ 3
// consecutive waypoints, so JᵀJ is block-banded (bandwidth 2).
//
// Solver (TrajoptOptions::solver, banded_lm.h): kBandedLm (default,
// Levenberg–Marquardt with the banded Cholesky, O(T·n³) per iteration) or
// kLbfgs (projected L-BFGS, the reference method). Chosen by measurement:
// bench/RESULTS.md "trajopt".
//
// Seeds of problem p, s = 0 .. num_seeds−1: s = 0 is the problem's
// initial_trajectory when given, else the linear interpolation
// x_t = x_0 + (t/(T−1))(x_goal − x_0) (x_goal: the fixed goal, else
// TrajoptProblem::goal, else x_0 with q_O = goal_object); s ≥ 1 adds a
// bump sin(π t/(T−1)) · ε to seed 0, ε_i ~ N(0, (σ/w_i)²), σ =
// seed_perturbation, drawn from a counter-based stream keyed by
// (random_seed, p, s) — identical on every platform and thread count.
// Seeds run in order; the problem stops after stop_after_successes
// successful seeds (0 = run all). The result is the successful seed of
// lowest cost (ties: lowest index), else the seed of smallest chain error.
//
// Success of a seed: at every waypoint the chain closes within
// (chain_position_tolerance, chain_rotation_tolerance) — for kFixed
// d = ‖p_WF(x_t) − p_WF*‖ and θ = ‖Log(R_WF*ᵀ R_WF(x_t))‖; for kPlanar
// d = |Δz| and θ = the angle between R_WFᵀ e_z and R_WF*ᵀ e_z —, the goal
// holds, and every term's blocks have violation ≤ its tolerance (e.g. no
// penetration). Velocity and acceleration limits are success conditions
// only when time scaling is off; with time scaling on (default) they hold
// on the scaled result by construction (time_scaling.h).
//
// Threads and determinism. Problems are taken by num_threads std::threads
// from a shared counter; each problem is solved start to end by one thread
// with that thread's workspaces, from inputs that do not depend on the
// thread, so every output but the timings is bitwise identical for any
// thread count — unless a deadline, time budget or cancellation cuts a
// solve short.
//
// Cost per LM iteration: T FKs, T chain Jacobians (O(T·depth·n)), the
// JᵀJ of the nonlinear terms, one banded Cholesky O(T·n³); no allocation
// in the iterations (workspaces are sized per problem).

#include <Eigen/Core>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "engine/kinematics/robot.h"
#include "engine/trajopt/banded_lm.h"
#include "engine/trajopt/residual_term.h"
#include "engine/trajopt/time_scaling.h"
#include "engine/vkc/chain_constraint.h"
#include "engine/vkc/vkc.h"

namespace automoma::trajopt {

enum class GoalType { kConfiguration, kObjectJoints, kFree };

/// One planning problem on the VKC of the call.
struct TrajoptProblem {
  Eigen::VectorXd start;  // x_0, size n, closes the chain
  GoalType goal_type = GoalType::kConfiguration;
  /// kConfiguration: x_{T−1} (size n, closes the chain). Otherwise an
  /// optional guess of x_{T−1} for the seeds (empty = none).
  Eigen::VectorXd goal;
  /// kObjectJoints: q_O at the last waypoint (VKC convention, vkc.h), size
  /// vkc.num_object_dofs.
  Eigen::VectorXd goal_object;
  /// Optional warm start (n × T): seed 0. Its first column is replaced by
  /// start, its last by a fixed goal; the object DoFs of its last column by
  /// goal_object.
  Eigen::MatrixXd initial_trajectory;
  /// Extra residual terms of this problem only (e.g. its scene's collision).
  std::vector<std::shared_ptr<const ResidualTerm>> terms;

  static TrajoptProblem ToConfiguration(Eigen::VectorXd start, Eigen::VectorXd goal);
  static TrajoptProblem ToObjectJoints(Eigen::VectorXd start, Eigen::VectorXd goal_object,
                                       Eigen::VectorXd goal_guess = {});
};

enum class TrajoptSolver { kBandedLm, kLbfgs };

struct TrajoptOptions {
  // ---- Trajectory shape.
  int num_waypoints = 32;  // T ≥ 3
  double dt = 0.15;        // s
  // ---- Per-DoF vectors (size n; empty = defaults). VkcDofVectors() maps a
  // robot description onto them.
  Eigen::VectorXd joint_weights;    // w > 0; default 1
  Eigen::VectorXd velocity_limits;  // > 0; default vkc.model.velocity_limit (URDF; +∞ when absent)
  Eigen::VectorXd acceleration_limits;  // > 0; default +∞
  Eigen::VectorXd jerk_limits;          // > 0; default +∞ (time scaling only)
  // ---- Objective (eq. 7).
  double velocity_weight = 1.0;      // c_v ≥ 0
  double acceleration_weight = 1.0;  // c_a ≥ 0
  bool rest_at_ends = true;
  // ---- Constraints as penalties.
  double chain_weight = 1e3;              // W_c (1/m), > 0
  double chain_orientation_weight = 0.1;  // ρ (m/rad), > 0
  double limit_weight = 10.0;             // W_l ≥ 0 (0 = no limit hinges)
  double limit_margin = 0.9;              // m ∈ (0, 1]
  // ---- Success.
  double chain_position_tolerance = 1e-3;  // m (the validator's strict mode)
  double chain_rotation_tolerance = 0.01;  // rad
  // ---- Solver.
  TrajoptSolver solver = TrajoptSolver::kBandedLm;
  LmOptions lm;
  LbfgsOptions lbfgs;
  // ---- Seeds.
  int num_seeds = 4;               // ≥ 1
  int stop_after_successes = 1;    // ≥ 0 (0 = run every seed)
  double seed_perturbation = 0.1;  // σ (rad or m, divided by w_i), ≥ 0
  uint64_t random_seed = 0;
  // ---- Batch.
  int num_threads = 1;  // 0 = std::thread::hardware_concurrency()
  double time_budget_s =
      std::numeric_limits<double>::infinity();  // whole call, wall clock (tightens `stop`)
  // ---- Chain polish of successful results, before time scaling: every
  // waypoint the problem leaves free (not x_0, not a fixed goal) is
  // projected onto h_chain = 0 with its object DoFs held (CloseChain,
  // chain_constraint.h). The penalty W_c leaves ~1e-3 rad at the object's
  // root, which a handle 0.6 m away sees as 0.6 mm; after the polish the
  // waypoints close to ~1e-9 and only the spline's chord error remains.
  bool close_chain = true;
  // ---- Time scaling and resampling of successful results.
  bool time_scale = true;
  TimeScalingOptions time_scaling;
  // ---- Extra residual terms for every problem (collision, ...).
  std::vector<std::shared_ptr<const ResidualTerm>> terms;
};

/// Copies the four vectors of VkcDofVectors (vkc.h) into options.
void SetDofVectors(const VkcDofVectors& vectors, TrajoptOptions& options);

/// Checks sizes, signs and ranges. InvalidArgument naming the field.
absl::Status ValidateTrajoptOptions(const Vkc& vkc, const TrajoptOptions& options);

enum class TrajoptOutcome {
  kSuccess,      // a seed met every success condition
  kTrajoptFail,  // every seed ran, none succeeded
  kTimedOut,     // time budget or deadline before a success
  kCancelled,    // cancelled (the best trajectory so far is still returned)
  kInvalid,      // malformed problem (message says why); nothing solved
};
std::string_view TrajoptOutcomeName(TrajoptOutcome outcome);

/// Cost and worst violation of one residual term.
struct TermReport {
  std::string name;
  double cost = 0.0;                                            // ½ Σ ‖r‖²
  double violation = -std::numeric_limits<double>::infinity();  // max over blocks
  double tolerance = std::numeric_limits<double>::infinity();
};

/// A trajectory's costs and constraint errors (EvaluateTrajectory, and the
/// per-seed and final reports).
struct TrajectoryEvaluation {
  double cost = 0.0;  // F(X)
  std::vector<TermReport> terms;
  double max_chain_position_error = 0.0;  // m, at the object's root (before close_chain)
  double max_chain_rotation_error = 0.0;  // rad
  int worst_chain_waypoint = -1;          // the waypoint of the largest normalized chain error
  double max_velocity_ratio = 0.0;        // max |ẋ_t,i| / v_max,i at the optimizer's dt
  double max_acceleration_ratio = 0.0;    // max |ẍ_t,i| / a_max,i
};

struct SeedReport {
  int seed = 0;
  bool success = false;
  SolveStatus status = SolveStatus::kMaxIterations;
  int iterations = 0;
  int evaluations = 0;
  double initial_cost = 0.0;
  double cost = 0.0;
  double max_chain_position_error = 0.0;
  double max_chain_rotation_error = 0.0;
  double time_s = 0.0;
};

struct TrajoptResult {
  TrajoptOutcome outcome = TrajoptOutcome::kTrajoptFail;
  std::string message;        // why kInvalid / the failed condition; empty on success
  Eigen::MatrixXd waypoints;  // n × T of the chosen seed (empty when kInvalid)
  double dt = 0.0;            // the optimizer's spacing (s)
  /// Time-scaled and resampled result (time_scale on and success).
  std::optional<TimedTrajectory> timed;
  TrajectoryEvaluation evaluation;  // of `waypoints`
  double goal_error = 0.0;  // kObjectJoints: max |q_O − goal|; kConfiguration: max |x_{T−1} − goal|
  int best_seed = -1;
  int iterations = 0;        // of the chosen seed
  int total_iterations = 0;  // over all seeds run
  int evaluations = 0;       // trajectory evaluations over all seeds
  int seeds_tried = 0;
  double solve_time_s = 0.0;  // wall time of this problem (one thread)
  std::vector<SeedReport> seeds;
};

/// Optimizes every problem (see the header comment); results in problem
/// order. Errors (the whole call): InvalidArgument for bad options (or a
/// null term). A malformed problem — sizes, non-finite values, start/goal
/// outside the joint limits or not closing the chain, kObjectJoints on a
/// VKC without object DoFs, a bad initial_trajectory — gives kInvalid for
/// that problem only. `stop` (the caller's cancel and deadline, tightened by
/// options.time_budget_s) is checked every iteration.
absl::StatusOr<std::vector<TrajoptResult>> OptimizeTrajectories(
    const Vkc& vkc, std::span<const TrajoptProblem> problems, const TrajoptOptions& options,
    const StopCondition& stop = {});

/// Costs and errors of a given trajectory X (n × T, spacing options.dt)
/// under the options' terms plus `extra_terms`. Errors: InvalidArgument for
/// bad options or a size mismatch.
absl::StatusOr<TrajectoryEvaluation> EvaluateTrajectory(
    const Vkc& vkc, const Eigen::MatrixXd& X, const TrajoptOptions& options,
    std::span<const std::shared_ptr<const ResidualTerm>> extra_terms = {});

}  // namespace automoma::trajopt
