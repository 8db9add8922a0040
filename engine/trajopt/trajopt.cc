#include "engine/trajopt/trajopt.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <thread>

#include "absl/strings/str_format.h"
#include "engine/common/status_macros.h"
#include "engine/common/random.h"
#include "engine/trajopt/trajectory_problem_internal.h"
#include "engine/vkc/chain_constraint.h"
#include "engine/vkc/so3.h"

namespace automoma::trajopt {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
using Clock = std::chrono::steady_clock;
}  // namespace

TrajoptProblem TrajoptProblem::ToConfiguration(Eigen::VectorXd start, Eigen::VectorXd goal) {
  TrajoptProblem p;
  p.start = std::move(start);
  p.goal_type = GoalType::kConfiguration;
  p.goal = std::move(goal);
  return p;
}

TrajoptProblem TrajoptProblem::ToObjectJoints(Eigen::VectorXd start, Eigen::VectorXd goal_object,
                                              Eigen::VectorXd goal_guess) {
  TrajoptProblem p;
  p.start = std::move(start);
  p.goal_type = GoalType::kObjectJoints;
  p.goal_object = std::move(goal_object);
  p.goal = std::move(goal_guess);
  return p;
}

std::string_view TrajoptOutcomeName(TrajoptOutcome outcome) {
  switch (outcome) {
    case TrajoptOutcome::kSuccess:
      return "SUCCESS";
    case TrajoptOutcome::kTrajoptFail:
      return "TRAJOPT_FAIL";
    case TrajoptOutcome::kTimedOut:
      return "TIMED_OUT";
    case TrajoptOutcome::kCancelled:
      return "CANCELLED";
    case TrajoptOutcome::kInvalid:
      return "INVALID";
  }
  return "UNKNOWN";
}

void SetDofVectors(const VkcDofVectors& vectors, TrajoptOptions& options) {
  options.joint_weights = vectors.joint_weights;
  options.velocity_limits = vectors.velocity_limits;
  options.acceleration_limits = vectors.acceleration_limits;
  options.jerk_limits = vectors.jerk_limits;
}

namespace {

absl::Status CheckPositiveVector(const Eigen::VectorXd& v, int n, const char* field) {
  if (v.size() == 0) return absl::OkStatus();
  if (v.size() != n) {
    return absl::InvalidArgumentError(
        absl::StrFormat("%s has size %d, the VKC has %d DoFs", field, v.size(), n));
  }
  for (int i = 0; i < n; ++i) {
    if (!(v[i] > 0.0) || std::isnan(v[i])) {
      return absl::InvalidArgumentError(
          absl::StrFormat("%s[%d] = %g, must be > 0", field, i, v[i]));
    }
  }
  return absl::OkStatus();
}

absl::Status CheckNonNegative(double value, const char* field) {
  if (!(value >= 0.0) || !std::isfinite(value)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("%s = %g, must be finite and >= 0", field, value));
  }
  return absl::OkStatus();
}

absl::Status CheckPositive(double value, const char* field) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("%s = %g, must be finite and > 0", field, value));
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status ValidateTrajoptOptions(const Vkc& vkc, const TrajoptOptions& o) {
  const int n = vkc.num_dofs();
  if (o.num_waypoints < 3) {
    return absl::InvalidArgumentError(
        absl::StrFormat("num_waypoints = %d, must be >= 3", o.num_waypoints));
  }
  AUTOMOMA_RETURN_IF_ERROR(CheckPositive(o.dt, "dt"));
  AUTOMOMA_RETURN_IF_ERROR(CheckPositiveVector(o.joint_weights, n, "joint_weights"));
  AUTOMOMA_RETURN_IF_ERROR(CheckPositiveVector(o.velocity_limits, n, "velocity_limits"));
  AUTOMOMA_RETURN_IF_ERROR(CheckPositiveVector(o.acceleration_limits, n, "acceleration_limits"));
  AUTOMOMA_RETURN_IF_ERROR(CheckPositiveVector(o.jerk_limits, n, "jerk_limits"));
  AUTOMOMA_RETURN_IF_ERROR(CheckNonNegative(o.velocity_weight, "velocity_weight"));
  AUTOMOMA_RETURN_IF_ERROR(CheckNonNegative(o.acceleration_weight, "acceleration_weight"));
  AUTOMOMA_RETURN_IF_ERROR(CheckPositive(o.chain_weight, "chain_weight"));
  AUTOMOMA_RETURN_IF_ERROR(CheckPositive(o.chain_orientation_weight, "chain_orientation_weight"));
  AUTOMOMA_RETURN_IF_ERROR(CheckNonNegative(o.limit_weight, "limit_weight"));
  if (!(o.limit_margin > 0.0 && o.limit_margin <= 1.0)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("limit_margin = %g, must be in (0, 1]", o.limit_margin));
  }
  AUTOMOMA_RETURN_IF_ERROR(CheckPositive(o.chain_position_tolerance, "chain_position_tolerance"));
  AUTOMOMA_RETURN_IF_ERROR(CheckPositive(o.chain_rotation_tolerance, "chain_rotation_tolerance"));
  if (o.lm.max_iterations < 1 || o.lbfgs.max_iterations < 1) {
    return absl::InvalidArgumentError("lm.max_iterations and lbfgs.max_iterations must be >= 1");
  }
  if (o.lbfgs.memory < 1) return absl::InvalidArgumentError("lbfgs.memory must be >= 1");
  if (o.num_seeds < 1)
    return absl::InvalidArgumentError(absl::StrFormat("num_seeds = %d, must be >= 1", o.num_seeds));
  if (o.stop_after_successes < 0)
    return absl::InvalidArgumentError("stop_after_successes must be >= 0");
  AUTOMOMA_RETURN_IF_ERROR(CheckNonNegative(o.seed_perturbation, "seed_perturbation"));
  if (o.num_threads < 0) return absl::InvalidArgumentError("num_threads must be >= 0");
  if (std::isnan(o.time_budget_s) || o.time_budget_s < 0.0) {
    return absl::InvalidArgumentError("time_budget_s must be >= 0");
  }
  if (o.time_scale && !(o.time_scaling.margin > 0.0 && o.time_scaling.margin <= 1.0)) {
    return absl::InvalidArgumentError("time_scaling.margin must be in (0, 1]");
  }
  for (const auto& term : o.terms) {
    if (term == nullptr)
      return absl::InvalidArgumentError("TrajoptOptions::terms holds a null term");
  }
  return absl::OkStatus();
}

namespace {

// Projects columns [first, last] of X onto the chain manifold (CloseChain),
// the object DoFs and pinned DoFs held. Nothing to do for kFree.
void CloseChainColumns(const Vkc& vkc, Eigen::MatrixXd& X, Eigen::Index first, Eigen::Index last,
                       const Eigen::VectorXd& weights) {
  if (vkc.num_residuals() == 0) return;
  const std::vector<int> held = ObjectAndPinnedDofs(vkc);
  ChainWorkspace ws(vkc);
  Eigen::VectorXd x(vkc.num_dofs());
  for (Eigen::Index t = first; t <= last; ++t) {
    x = X.col(t);
    CloseChain(vkc, ws, x, held, weights);
    X.col(t) = x;
  }
}

// Options with defaults filled and the built-in terms constructed.
struct ResolvedOptions {
  Eigen::VectorXd weights, vmax, amax, jmax;
  std::vector<std::shared_ptr<const ResidualTerm>> builtin;
};

ResolvedOptions Resolve(const Vkc& vkc, const TrajoptOptions& o) {
  const int n = vkc.num_dofs();
  ResolvedOptions r;
  r.weights = o.joint_weights.size() ? o.joint_weights : Eigen::VectorXd::Ones(n);
  r.vmax = o.velocity_limits.size() ? o.velocity_limits : vkc.model.velocity_limit;
  r.amax =
      o.acceleration_limits.size() ? o.acceleration_limits : Eigen::VectorXd::Constant(n, kInf);
  r.jmax = o.jerk_limits.size() ? o.jerk_limits : Eigen::VectorXd::Constant(n, kInf);
  if (o.velocity_weight > 0.0) {
    r.builtin.push_back(std::make_shared<VelocitySmoothnessTerm>(r.weights, o.velocity_weight));
  }
  if (o.acceleration_weight > 0.0) {
    r.builtin.push_back(
        std::make_shared<AccelerationSmoothnessTerm>(r.weights, o.acceleration_weight));
    if (o.rest_at_ends)
      r.builtin.push_back(std::make_shared<RestAtEndsTerm>(r.weights, o.acceleration_weight));
  }
  if (vkc.num_residuals() > 0) {
    r.builtin.push_back(
        std::make_shared<ChainClosureTerm>(o.chain_weight, o.chain_orientation_weight));
  }
  // Limits are success conditions only without time scaling (violation ≤ 0).
  const double limit_tolerance = o.time_scale ? kInf : 0.0;
  if (o.limit_weight > 0.0 && r.vmax.array().isFinite().any()) {
    r.builtin.push_back(std::make_shared<VelocityLimitTerm>(r.vmax, o.limit_weight, o.limit_margin,
                                                            limit_tolerance));
  }
  if (o.limit_weight > 0.0 && r.amax.array().isFinite().any()) {
    r.builtin.push_back(std::make_shared<AccelerationLimitTerm>(r.amax, o.limit_weight,
                                                                o.limit_margin, limit_tolerance));
  }
  return r;
}

double WrapToPi(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a;
}

bool IsContinuous(const Vkc& vkc, int i) {
  return vkc.model.dof_type[i] == JointType::kContinuous ||
         (std::isinf(vkc.model.lower[i]) && std::isinf(vkc.model.upper[i]) &&
          vkc.model.dof_type[i] == JointType::kRevolute);
}

// Per-problem validation; returns "" when OK.
std::string CheckProblem(const Vkc& vkc, const TrajoptProblem& p, const TrajoptOptions& o,
                         ChainWorkspace& ws) {
  const int n = vkc.num_dofs(), T = o.num_waypoints;
  auto check_state = [&](const Eigen::VectorXd& x, const char* what, bool closed) -> std::string {
    if (x.size() != n)
      return absl::StrFormat("%s has size %d, the VKC has %d DoFs", what, x.size(), n);
    if (!x.allFinite()) return absl::StrFormat("%s is not finite", what);
    for (int i = 0; i < n; ++i) {
      const double tol = 1e-9 * (1.0 + std::abs(x[i]));
      if (x[i] < vkc.model.lower[i] - tol || x[i] > vkc.model.upper[i] + tol) {
        return absl::StrFormat("%s: DoF '%s' = %g is outside its limits [%g, %g]", what,
                               vkc.model.dof_names[i], x[i], vkc.model.lower[i],
                               vkc.model.upper[i]);
      }
    }
    if (closed) {
      ForwardKinematics(vkc.model, ws.data, x, vkc.X_W_robot_root);
      const ChainDrift e = ChainDriftAfterFk(vkc, ws.data);
      if (std::max(e.position, e.grasp_position) > o.chain_position_tolerance ||
          e.rotation > o.chain_rotation_tolerance) {
        return absl::StrFormat(
            "%s does not close the chain (d = %.3g m at the object, %.3g m at the grasp, theta = "
            "%.3g rad; tolerance "
            "%g m, %g rad)",
            what, e.position, e.grasp_position, e.rotation, o.chain_position_tolerance,
            o.chain_rotation_tolerance);
      }
    }
    return "";
  };
  if (std::string m = check_state(p.start, "start", true); !m.empty()) return m;
  switch (p.goal_type) {
    case GoalType::kConfiguration:
      if (std::string m = check_state(p.goal, "goal", true); !m.empty()) return m;
      break;
    case GoalType::kObjectJoints: {
      const int m = vkc.num_object_dofs;
      if (m == 0) return "goal_type kObjectJoints on a VKC without object DoFs";
      if (p.goal_object.size() != m) {
        return absl::StrFormat("goal_object has size %d, the VKC has %d object DoFs",
                               p.goal_object.size(), m);
      }
      if (!p.goal_object.allFinite()) return "goal_object is not finite";
      const int o0 = n - m;
      for (int k = 0; k < m; ++k) {
        const double v = p.goal_object[k];
        if (v < vkc.model.lower[o0 + k] || v > vkc.model.upper[o0 + k]) {
          return absl::StrFormat("goal_object: DoF '%s' = %g is outside its limits [%g, %g]",
                                 vkc.model.dof_names[o0 + k], v, vkc.model.lower[o0 + k],
                                 vkc.model.upper[o0 + k]);
        }
      }
      [[fallthrough]];
    }
    case GoalType::kFree:
      if (p.goal.size() != 0) {
        if (std::string m = check_state(p.goal, "goal guess", false); !m.empty()) return m;
      }
      break;
  }
  if (p.initial_trajectory.size() != 0) {
    if (p.initial_trajectory.rows() != n || p.initial_trajectory.cols() != T) {
      return absl::StrFormat("initial_trajectory is %d x %d, expected %d x %d",
                             p.initial_trajectory.rows(), p.initial_trajectory.cols(), n, T);
    }
    if (!p.initial_trajectory.allFinite()) return "initial_trajectory is not finite";
  }
  for (const auto& term : p.terms) {
    if (term == nullptr) return "TrajoptProblem::terms holds a null term";
  }
  return "";
}

// Everything one thread reuses across problems.
struct ThreadWorkspace {
  internal::TrajectoryProblem problem;
  BandedLmWorkspace lm;
  LbfgsWorkspace lbfgs;
  Eigen::MatrixXd seed0, best;
  Eigen::VectorXd z, lo, hi;
  std::vector<double> term_cost, term_violation;
};

struct SeedOutcome {
  bool success = false;
  double chain_score = kInf;  // max normalized chain error
  std::string failure;
};

// Evaluates the problem's current X: fills `eval` and the success verdict.
SeedOutcome Assess(const Vkc& vkc, const TrajoptOptions& o, const ResolvedOptions& r,
                   std::span<const ResidualTerm* const> terms, ThreadWorkspace& tw,
                   TrajectoryEvaluation* eval) {
  internal::TrajectoryProblem& prob = tw.problem;
  eval->cost = prob.Report(&tw.term_cost, &tw.term_violation);
  eval->terms.resize(terms.size());
  SeedOutcome out;
  for (size_t k = 0; k < terms.size(); ++k) {
    TermReport& t = eval->terms[k];
    t.name = std::string(terms[k]->name());
    t.cost = tw.term_cost[k];
    t.violation = tw.term_violation[k];
    t.tolerance = terms[k]->tolerance();
    if (t.violation > t.tolerance && out.failure.empty()) {
      out.failure = absl::StrFormat("term '%s' violated by %.3g (tolerance %g)", t.name,
                                    t.violation, t.tolerance);
    }
  }
  const int T = prob.num_waypoints();
  eval->max_chain_position_error = eval->max_chain_rotation_error = 0.0;
  eval->worst_chain_waypoint = -1;
  double worst = -1.0;
  for (int t = 0; t < T; ++t) {
    const ChainDrift e = ChainDriftAfterFk(vkc, prob.data(t));
    // At the object's root: the waypoints are polished onto the manifold
    // after success (close_chain), and the validator checks the grasp.
    eval->max_chain_position_error = std::max(eval->max_chain_position_error, e.position);
    eval->max_chain_rotation_error = std::max(eval->max_chain_rotation_error, e.rotation);
    const double score =
        std::max(e.position / o.chain_position_tolerance, e.rotation / o.chain_rotation_tolerance);
    if (score > worst) {
      worst = score;
      eval->worst_chain_waypoint = t;
    }
  }
  out.chain_score = worst;
  // Finite-difference limit ratios at dt.
  const Eigen::MatrixXd& X = prob.X;
  const int n = static_cast<int>(X.rows());
  eval->max_velocity_ratio = eval->max_acceleration_ratio = 0.0;
  for (int t = 0; t + 1 < T; ++t) {
    for (int i = 0; i < n; ++i) {
      const double v = std::abs(X(i, t + 1) - X(i, t)) / o.dt;
      if (std::isfinite(r.vmax[i]))
        eval->max_velocity_ratio = std::max(eval->max_velocity_ratio, v / r.vmax[i]);
      if (t >= 1 && std::isfinite(r.amax[i])) {
        const double a = std::abs(X(i, t + 1) - 2.0 * X(i, t) + X(i, t - 1)) / (o.dt * o.dt);
        eval->max_acceleration_ratio = std::max(eval->max_acceleration_ratio, a / r.amax[i]);
      }
    }
  }
  if (worst > 1.0 && out.failure.empty()) {
    out.failure = absl::StrFormat("chain not closed at waypoint %d (d = %.3g m, theta = %.3g rad)",
                                  eval->worst_chain_waypoint, eval->max_chain_position_error,
                                  eval->max_chain_rotation_error);
  }
  out.success = out.failure.empty();
  return out;
}

// The problem's goal with continuous DoFs of a fixed goal unwrapped toward
// the start (the start itself for a free goal); kObjectJoints sets q_O.
Eigen::VectorXd UnwrappedGoal(const Vkc& vkc, const TrajoptProblem& p) {
  const int n = vkc.num_dofs();
  Eigen::VectorXd goal = p.start;
  if (p.goal.size() == n) {
    goal = p.goal;
    for (int i = 0; i < n; ++i) {
      if (IsContinuous(vkc, i)) goal[i] = p.start[i] + WrapToPi(goal[i] - p.start[i]);
    }
  }
  if (p.goal_type == GoalType::kObjectJoints) goal.tail(vkc.num_object_dofs) = p.goal_object;
  return goal;
}

// Bounds of the free waypoints (the joint limits; kObjectJoints pins q_O of
// the last one) and seed 0 (the initial trajectory, else the straight line).
void SetupBoundsAndSeed(const Vkc& vkc, const TrajoptProblem& p, const TrajoptOptions& o,
                        const Eigen::VectorXd& goal, int num_free, ThreadWorkspace& tw) {
  const int n = vkc.num_dofs(), T = o.num_waypoints;
  const int o0 = n - vkc.num_object_dofs;
  const int dim = num_free * n;
  tw.lo.resize(dim);
  tw.hi.resize(dim);
  for (int b = 0; b < num_free; ++b) {
    tw.lo.segment(b * n, n) = vkc.model.lower;
    tw.hi.segment(b * n, n) = vkc.model.upper;
  }
  if (p.goal_type == GoalType::kObjectJoints) {
    for (int k = 0; k < vkc.num_object_dofs; ++k) {
      tw.lo[(num_free - 1) * n + o0 + k] = tw.hi[(num_free - 1) * n + o0 + k] = p.goal_object[k];
    }
  }
  tw.seed0.resize(n, T);
  if (p.initial_trajectory.size() != 0) {
    tw.seed0 = p.initial_trajectory;
  } else {
    for (int t = 0; t < T; ++t) {
      const double s = static_cast<double>(t) / (T - 1);
      tw.seed0.col(t) = p.start + s * (goal - p.start);
    }
  }
  tw.seed0.col(0) = p.start;
  if (p.goal_type == GoalType::kConfiguration) tw.seed0.col(T - 1) = goal;
  if (p.goal_type == GoalType::kObjectJoints)
    tw.seed0.col(T - 1).tail(vkc.num_object_dofs) = p.goal_object;
}

// Seeds in order: seed s > 0 perturbs seed 0 by a sine bump of N(0, σ/w_i)
// amplitudes; keeps the best (a success over a failure, then the lower cost,
// or the lower chain score among failures) in tw.best and `result`.
struct SeedSearch {
  bool best_success = false;
  SolveStatus last_status = SolveStatus::kConverged;
};

SeedSearch RunSeeds(const Vkc& vkc, int problem_index, const TrajoptOptions& o,
                    const ResolvedOptions& r, const std::vector<const ResidualTerm*>& terms,
                    int num_free, const StopCondition& stop, ThreadWorkspace& tw,
                    TrajoptResult& result) {
  const int n = vkc.num_dofs(), T = o.num_waypoints, dim = num_free * n;
  SeedSearch search;
  int successes = 0;
  bool have_best = false;
  double best_cost = kInf, best_chain = kInf;
  TrajectoryEvaluation eval;
  for (int s = 0; s < o.num_seeds; ++s) {
    const auto t_seed = Clock::now();
    tw.problem.X = tw.seed0;
    if (s > 0 && o.seed_perturbation > 0.0) {
      Rng rng(o.random_seed, static_cast<uint64_t>(problem_index), static_cast<uint64_t>(s));
      Eigen::VectorXd eps(n);
      for (int i = 0; i < n; ++i) eps[i] = rng.Normal() * o.seed_perturbation / r.weights[i];
      for (int t = 1; t < T - 1; ++t) {
        tw.problem.X.col(t) += std::sin(std::numbers::pi * t / (T - 1)) * eps;
      }
    }
    tw.z = Eigen::Map<const Eigen::VectorXd>(tw.problem.X.data() + n, dim);
    SolveSummary summary;
    if (o.solver == TrajoptSolver::kBandedLm) {
      summary =
          SolveBandedLm(tw.problem, tw.z.data(), tw.lo.data(), tw.hi.data(), o.lm, stop, tw.lm);
    } else {
      summary = SolveProjectedLbfgs(tw.problem, tw.z.data(), tw.lo.data(), tw.hi.data(), o.lbfgs,
                                    stop, tw.lbfgs);
    }
    // The problem's X holds the last evaluated point; restore the accepted one.
    Eigen::Map<Eigen::VectorXd>(tw.problem.X.data() + n, dim) = tw.z;
    const SeedOutcome so = Assess(vkc, o, r, terms, tw, &eval);
    SeedReport report;
    report.seed = s;
    report.success = so.success;
    report.status = summary.status;
    report.iterations = summary.iterations;
    report.evaluations = summary.evaluations;
    report.initial_cost = summary.initial_cost;
    report.cost = eval.cost;
    report.max_chain_position_error = eval.max_chain_position_error;
    report.max_chain_rotation_error = eval.max_chain_rotation_error;
    report.time_s = std::chrono::duration<double>(Clock::now() - t_seed).count();
    result.seeds.push_back(report);
    result.total_iterations += summary.iterations;
    result.evaluations += summary.evaluations;
    ++result.seeds_tried;
    search.last_status = summary.status;

    const bool better = !have_best || (so.success && !search.best_success) ||
                        (so.success == search.best_success &&
                         (so.success ? eval.cost < best_cost : so.chain_score < best_chain));
    if (better) {
      have_best = true;
      search.best_success = so.success;
      best_cost = eval.cost;
      best_chain = so.chain_score;
      tw.best = tw.problem.X;
      result.evaluation = eval;
      result.best_seed = s;
      result.iterations = summary.iterations;
      result.message = so.failure;
    }
    if (so.success) ++successes;
    if (summary.status == SolveStatus::kCancelled || summary.status == SolveStatus::kTimedOut)
      break;
    if (o.stop_after_successes > 0 && successes >= o.stop_after_successes) break;
  }
  return search;
}

// A success's finish: the exact object goal, the chain polish of the free
// waypoints, and the time-scaled samples (closed too).
void FinishSuccess(const Vkc& vkc, const TrajoptProblem& p, const TrajoptOptions& o,
                   const ResolvedOptions& r, TrajoptResult& result) {
  const int T = o.num_waypoints;
  const bool fixed_goal = p.goal_type == GoalType::kConfiguration;
  if (p.goal_type == GoalType::kObjectJoints) {
    // The goal is met to rounding; make it exact, so that a segment that
    // ends at φ and the one that starts there agree bit for bit (grasp
    // switching holds the object at exactly that value in between).
    result.waypoints.col(T - 1).tail(vkc.num_object_dofs) = p.goal_object;
  }
  if (o.close_chain)
    CloseChainColumns(vkc, result.waypoints, 1, fixed_goal ? T - 2 : T - 1, r.weights);
  if (!o.time_scale) return;
  absl::StatusOr<TimedTrajectory> timed =
      TimeScaleAndResample(result.waypoints, o.dt, r.vmax, r.amax, r.jmax, o.time_scaling);
  if (!timed.ok()) {
    result.outcome = TrajoptOutcome::kTrajoptFail;
    result.message = "time scaling: " + std::string(timed.status().message());
    return;
  }
  result.timed = *std::move(timed);
  if (o.close_chain) {
    // The spline between closed waypoints leaves the manifold by its chord
    // error (measured: up to 1 mm at a fridge's root on a 20 ms resampling):
    // close the samples too, ends excepted (they are the waypoints). The
    // corrections are smooth and far inside the scaling's margin on velocity.
    CloseChainColumns(vkc, result.timed->samples, 1, result.timed->samples.cols() - 2, r.weights);
  }
}

void SolveOne(const Vkc& vkc, const TrajoptProblem& p, int problem_index, const TrajoptOptions& o,
              const ResolvedOptions& r, const StopCondition& stop, ThreadWorkspace& tw,
              TrajoptResult& result) {
  const auto t_begin = Clock::now();
  const int T = o.num_waypoints;
  result = TrajoptResult{};
  result.dt = o.dt;
  {
    ChainWorkspace ws(vkc);
    if (std::string m = CheckProblem(vkc, p, o, ws); !m.empty()) {
      result.outcome = TrajoptOutcome::kInvalid;
      result.message = m;
      return;
    }
  }
  // Terms: built-in, call-wide, this problem's.
  std::vector<const ResidualTerm*> terms;
  for (const auto& t : r.builtin) terms.push_back(t.get());
  for (const auto& t : o.terms) terms.push_back(t.get());
  for (const auto& t : p.terms) terms.push_back(t.get());
  const bool fixed_goal = p.goal_type == GoalType::kConfiguration;
  const int num_free = fixed_goal ? T - 2 : T - 1;
  tw.problem.Setup(vkc, T, o.dt, terms, 1, num_free);
  const Eigen::VectorXd goal = UnwrappedGoal(vkc, p);
  SetupBoundsAndSeed(vkc, p, o, goal, num_free, tw);

  const SeedSearch search = RunSeeds(vkc, problem_index, o, r, terms, num_free, stop, tw, result);
  result.waypoints = tw.best;
  if (fixed_goal) {
    result.goal_error = (result.waypoints.col(T - 1) - goal).cwiseAbs().maxCoeff();
  } else if (p.goal_type == GoalType::kObjectJoints) {
    result.goal_error = (result.waypoints.col(T - 1).tail(vkc.num_object_dofs) - p.goal_object)
                            .cwiseAbs()
                            .maxCoeff();
  }
  if (search.last_status == SolveStatus::kCancelled) {
    result.outcome = TrajoptOutcome::kCancelled;
    if (result.message.empty()) result.message = "cancelled";
  } else if (search.best_success) {
    result.outcome = TrajoptOutcome::kSuccess;
    result.message.clear();
    FinishSuccess(vkc, p, o, r, result);
  } else if (search.last_status == SolveStatus::kTimedOut) {
    result.outcome = TrajoptOutcome::kTimedOut;
    result.message = "time budget or deadline reached: " + result.message;
  } else {
    result.outcome = TrajoptOutcome::kTrajoptFail;
  }
  result.solve_time_s = std::chrono::duration<double>(Clock::now() - t_begin).count();
}

}  // namespace

absl::StatusOr<std::vector<TrajoptResult>> OptimizeTrajectories(
    const Vkc& vkc, std::span<const TrajoptProblem> problems, const TrajoptOptions& options,
    const StopCondition& caller_stop) {
  AUTOMOMA_RETURN_IF_ERROR(ValidateTrajoptOptions(vkc, options));
  const ResolvedOptions resolved = Resolve(vkc, options);
  const StopCondition stop = caller_stop.WithBudget(options.time_budget_s);
  std::vector<TrajoptResult> results(problems.size());
  int threads = options.num_threads == 0 ? static_cast<int>(std::thread::hardware_concurrency())
                                         : options.num_threads;
  threads = std::max(1, std::min<int>(threads, static_cast<int>(problems.size())));
  std::atomic<size_t> next{0};
  auto worker = [&]() {
    ThreadWorkspace tw;
    for (size_t i = next.fetch_add(1); i < problems.size(); i = next.fetch_add(1)) {
      const StopReason reason = stop.Check();
      if (reason != StopReason::kNone) {
        const bool cancelled = reason == StopReason::kCancelled;
        results[i] = TrajoptResult{};
        results[i].dt = options.dt;
        results[i].outcome = cancelled ? TrajoptOutcome::kCancelled : TrajoptOutcome::kTimedOut;
        results[i].message =
            cancelled ? "cancelled before start" : "time budget or deadline reached before start";
        continue;
      }
      SolveOne(vkc, problems[i], static_cast<int>(i), options, resolved, stop, tw, results[i]);
    }
  };
  if (threads == 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    pool.reserve(threads);
    for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
    for (std::thread& th : pool) th.join();
  }
  return results;
}

absl::StatusOr<TrajectoryEvaluation> EvaluateTrajectory(
    const Vkc& vkc, const Eigen::MatrixXd& X, const TrajoptOptions& options,
    std::span<const std::shared_ptr<const ResidualTerm>> extra_terms) {
  AUTOMOMA_RETURN_IF_ERROR(ValidateTrajoptOptions(vkc, options));
  if (X.rows() != vkc.num_dofs() || X.cols() != options.num_waypoints) {
    return absl::InvalidArgumentError(absl::StrFormat("trajectory is %d x %d, expected %d x %d",
                                                      X.rows(), X.cols(), vkc.num_dofs(),
                                                      options.num_waypoints));
  }
  for (const auto& t : extra_terms) {
    if (t == nullptr) return absl::InvalidArgumentError("extra_terms holds a null term");
  }
  const ResolvedOptions resolved = Resolve(vkc, options);
  std::vector<const ResidualTerm*> terms;
  for (const auto& t : resolved.builtin) terms.push_back(t.get());
  for (const auto& t : options.terms) terms.push_back(t.get());
  for (const auto& t : extra_terms) terms.push_back(t.get());
  ThreadWorkspace tw;
  tw.problem.Setup(vkc, options.num_waypoints, options.dt, terms, 1, options.num_waypoints - 1);
  tw.problem.X = X;
  TrajectoryEvaluation eval;
  Assess(vkc, options, resolved, terms, tw, &eval);
  return eval;
}

}  // namespace automoma::trajopt
