#include "engine/ik/ik.h"

#include <algorithm>
#include <atomic>
#include <climits>
#include <cmath>
#include <mutex>
#include <thread>

#include "absl/strings/str_cat.h"
#include "engine/common/random.h"
#include "engine/common/status_macros.h"
#include "engine/ik/ik_cluster.h"
#include "engine/ik/ik_solver_internal.h"

namespace automoma {
namespace {

using Clock = std::chrono::steady_clock;
using ik_internal::CompiledGoal;
using ik_internal::Context;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// One work item's output.
struct WaveRecord {
  bool done = false;
  bool interrupted = false;  // cut by a stop before all its seeds ran
  int seeds_tried = 0;
  std::vector<IkSolution> solutions;  // successful seeds, in seed order
};

struct GoalState {
  std::mutex mutex;
  std::vector<WaveRecord> waves;            // grown as waves finish (num_seeds may be huge)
  int prefix_end = 0;                       // waves [0, prefix_end) are complete and accounted
  std::vector<Eigen::VectorXd> unique;      // unique solutions of the prefix
  std::atomic<int> resolved_wave{INT_MAX};  // last wave of the result once enough solutions
  double compute_time_s = 0.0;
};

bool IsUnique(const JointMetric& metric, const std::vector<Eigen::VectorXd>& kept,
              const Eigen::VectorXd& q, double threshold) {
  for (const Eigen::VectorXd& k : kept) {
    if (metric.Distance(k, q) <= threshold) return false;
  }
  return true;
}

// Advances the goal's complete prefix; called with the goal's mutex held.
// Returns true when this call finished the goal: enough solutions, or all
// `num_waves` waves accounted.
bool AdvancePrefix(GoalState& st, const JointMetric& metric, const IkOptions& o, int num_waves) {
  if (st.resolved_wave.load() != INT_MAX || st.prefix_end == num_waves) return false;
  const int W = static_cast<int>(st.waves.size());
  while (st.prefix_end < W && st.waves[st.prefix_end].done &&
         !st.waves[st.prefix_end].interrupted) {
    for (const IkSolution& s : st.waves[st.prefix_end].solutions) {
      if (IsUnique(metric, st.unique, s.q, o.unique_distance)) st.unique.push_back(s.q);
    }
    ++st.prefix_end;
    if (o.enough_solutions > 0 && static_cast<int>(st.unique.size()) >= o.enough_solutions) {
      st.resolved_wave.store(st.prefix_end - 1);
      return true;
    }
  }
  return st.prefix_end == num_waves;
}

// The goals that compile, with their original index and random-stream key
// (IkGoal::stream_index when set); the others are marked kInvalid.
struct CompiledGoals {
  std::vector<CompiledGoal> goals;
  std::vector<int> original_index;
  std::vector<int> stream_key;
  int max_rows = 1;
};

CompiledGoals CompileGoals(const Context& ctx, std::span<const IkGoal> goals,
                           std::vector<IkResult>& results) {
  CompiledGoals out;
  for (size_t g = 0; g < goals.size(); ++g) {
    absl::StatusOr<CompiledGoal> c = ik_internal::CompileGoal(ctx, goals[g]);
    if (!c.ok()) {
      results[g].outcome = IkOutcome::kInvalid;
      results[g].message = std::string(c.status().message());
      continue;
    }
    out.max_rows = std::max(out.max_rows, c->num_rows);
    out.goals.push_back(*std::move(c));
    out.original_index.push_back(static_cast<int>(g));
    out.stream_key.push_back(goals[g].stream_index >= 0 ? goals[g].stream_index
                                                        : static_cast<int>(g));
  }
  return out;
}

// The seeds [first, end) of one wave of one goal, stopping early once the
// wave alone has enough unique solutions or a stop is seen.
WaveRecord SolveWave(const Context& ctx, const JointMetric& metric, const IkOptions& options,
                     const CompiledGoal& goal, int stream_key, int first, int end,
                     ik_internal::Workspace& ws, StopPoller& stop) {
  WaveRecord rec;
  std::vector<Eigen::VectorXd> wave_unique;
  Eigen::VectorXd x(ctx.model->num_dofs);
  for (int s = first; s < end; ++s) {
    const Clock::time_point ts = Clock::now();
    ik_internal::MakeSeed(ctx, goal, stream_key, s, x);
    const ik_internal::SeedResult sr = ik_internal::SolveSeed(ctx, goal, ws, x, stop);
    ++rec.seeds_tried;
    if (sr.success) {
      IkSolution sol;
      ik_internal::WrapContinuous(ctx, x);
      sol.q = x;
      sol.position_error = sr.errors.position;
      sol.rotation_error = sr.errors.rotation;
      sol.cost = sr.errors.cost;
      sol.seed_index = s;
      sol.iterations = sr.iterations;
      sol.time_s = Seconds(Clock::now() - ts);
      if (IsUnique(metric, wave_unique, sol.q, options.unique_distance))
        wave_unique.push_back(sol.q);
      rec.solutions.push_back(std::move(sol));
    }
    if (sr.exit == ik_internal::SeedExit::kStopped) {
      rec.interrupted = true;  // even a success here would have converged further
      break;
    }
    if (options.enough_solutions > 0 &&
        static_cast<int>(wave_unique.size()) >= options.enough_solutions)
      break;
  }
  return rec;
}

// Work items are (wave, goal) pairs in wave-major order, taken by every
// thread from one counter; a goal's later waves are skipped once its
// complete prefix has enough solutions. Returns why it stopped, if it did.
StopReason RunWaves(const Context& ctx, const JointMetric& metric, const IkOptions& options,
                    const CompiledGoals& compiled, const StopCondition& stop,
                    std::vector<GoalState>& states) {
  const int G = static_cast<int>(compiled.goals.size());
  const int S = options.seeds_per_wave;
  const int W = (options.num_seeds + S - 1) / S;
  std::atomic<int> latch{0};
  std::atomic<int> unresolved{G};  // goals that may still need waves
  std::atomic<int64_t> next{0};
  const int64_t total = static_cast<int64_t>(G) * W;

  auto worker = [&] {
    ik_internal::Workspace ws(ctx, compiled.max_rows);
    StopPoller poller(stop, &latch);
    while (latch.load(std::memory_order_relaxed) == 0 &&
           unresolved.load(std::memory_order_relaxed) > 0) {
      const int64_t u = next.fetch_add(1);
      if (u >= total) break;
      const int w = static_cast<int>(u / G);
      const int gi = static_cast<int>(u % G);
      GoalState& st = states[gi];
      if (w > st.resolved_wave.load()) continue;
      const Clock::time_point t0 = Clock::now();
      WaveRecord rec = SolveWave(ctx, metric, options, compiled.goals[gi], compiled.stream_key[gi],
                                 w * S, std::min(options.num_seeds, (w + 1) * S), ws, poller);
      const double dt = Seconds(Clock::now() - t0);
      std::lock_guard<std::mutex> lock(st.mutex);
      rec.done = true;
      if (static_cast<int>(st.waves.size()) <= w) st.waves.resize(w + 1);
      st.waves[w] = std::move(rec);
      st.compute_time_s += dt;
      if (AdvancePrefix(st, metric, options, W)) unresolved.fetch_sub(1);
    }
  };

  int threads = options.num_threads > 0
                    ? options.num_threads
                    : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = static_cast<int>(std::min<int64_t>(threads, total));
  std::vector<std::thread> pool;
  pool.reserve(threads - 1);
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  return LatchedReason(latch);
}

// One goal's result from its accounted waves: the unique solutions of the
// complete prefix (or of everything that ran, when a stop cut it short),
// clustered to max_clusters representatives.
void AssembleResult(const JointMetric& metric, const IkOptions& options, GoalState& st,
                    int num_waves, int stream_key, StopReason stop_reason, IkResult& res) {
  const int resolved = st.resolved_wave.load();
  const bool complete = resolved != INT_MAX || st.prefix_end == num_waves;
  const int last = resolved != INT_MAX ? resolved : static_cast<int>(st.waves.size()) - 1;
  std::vector<IkSolution> sols;
  for (int w = 0; w <= last; ++w) {
    const WaveRecord& rec = st.waves[w];
    if (!rec.done) continue;
    if (complete && w >= st.prefix_end && resolved == INT_MAX) continue;
    res.seeds_tried += rec.seeds_tried;
    for (const IkSolution& s : rec.solutions) sols.push_back(s);
  }
  res.num_converged = static_cast<int>(sols.size());
  res.interrupted = !complete;
  res.solve_time_s = st.compute_time_s;
  Eigen::MatrixXd Q(metric.weights.size(), sols.size());
  for (size_t j = 0; j < sols.size(); ++j) Q.col(j) = sols[j].q;
  const std::vector<int> unique = UniqueColumns(metric, Q, options.unique_distance);
  res.num_unique = static_cast<int>(unique.size());
  if (options.max_clusters > 0 && static_cast<int>(unique.size()) > options.max_clusters) {
    Eigen::MatrixXd U(Q.rows(), unique.size());
    for (size_t j = 0; j < unique.size(); ++j) U.col(j) = Q.col(unique[j]);
    const Clustering c = KMeansPlusPlus(metric, U, options.max_clusters,
                                        options.cluster_seed ^ (kGoldenGamma * (stream_key + 1)));
    for (size_t k = 0; k < c.representatives.size(); ++k) {
      IkSolution s = sols[unique[c.representatives[k]]];
      s.cluster_size = c.cluster_size[k];
      res.solutions.push_back(std::move(s));
    }
  } else {
    for (int j : unique) res.solutions.push_back(sols[j]);
  }
  if (!res.solutions.empty()) {
    res.outcome = IkOutcome::kSuccess;
  } else if (!complete) {
    res.outcome =
        stop_reason == StopReason::kCancelled ? IkOutcome::kCancelled : IkOutcome::kTimedOut;
  } else {
    res.outcome = IkOutcome::kIkFail;
  }
}

absl::StatusOr<std::vector<IkResult>> Solve(const Model& model, const Vkc* vkc,
                                            std::span<const IkGoal> goals, const IkOptions& options,
                                            const StopCondition& caller_stop) {
  const StopCondition stop = caller_stop.WithBudget(options.time_budget_s);
  AUTOMOMA_RETURN_IF_ERROR(ValidateIkOptions(model, options));
  const Context ctx = ik_internal::MakeContext(model, vkc, options);
  const JointMetric metric = JointMetric::ForModel(model, ctx.weights);
  std::vector<IkResult> results(goals.size());
  const CompiledGoals compiled = CompileGoals(ctx, goals, results);
  const int G = static_cast<int>(compiled.goals.size());
  if (G == 0) return results;
  std::vector<GoalState> states(G);
  const StopReason reason = RunWaves(ctx, metric, options, compiled, stop, states);
  const int num_waves = (options.num_seeds + options.seeds_per_wave - 1) / options.seeds_per_wave;
  for (int gi = 0; gi < G; ++gi) {
    AssembleResult(metric, options, states[gi], num_waves, compiled.stream_key[gi], reason,
                   results[compiled.original_index[gi]]);
  }
  return results;
}

}  // namespace

std::string_view IkOutcomeName(IkOutcome outcome) {
  switch (outcome) {
    case IkOutcome::kSuccess:
      return "SUCCESS";
    case IkOutcome::kIkFail:
      return "IK_FAIL";
    case IkOutcome::kTimedOut:
      return "TIMED_OUT";
    case IkOutcome::kCancelled:
      return "CANCELLED";
    case IkOutcome::kInvalid:
      return "INVALID";
  }
  return "UNKNOWN";
}

absl::Status ValidateIkOptions(const Model& model, const IkOptions& o) {
  auto bad = [](auto&&... parts) {
    return absl::InvalidArgumentError(absl::StrCat("IkOptions.", parts...));
  };
  const int n = model.num_dofs;
  if (!(o.tolerance.position > 0.0) || !std::isfinite(o.tolerance.position)) {
    return bad("tolerance.position must be positive and finite, got ", o.tolerance.position);
  }
  if (!(o.tolerance.rotation > 0.0) || !std::isfinite(o.tolerance.rotation)) {
    return bad("tolerance.rotation must be positive and finite, got ", o.tolerance.rotation);
  }
  if (o.num_seeds < 1) return bad("num_seeds must be >= 1, got ", o.num_seeds);
  if (o.seeds_per_wave < 1) return bad("seeds_per_wave must be >= 1, got ", o.seeds_per_wave);
  if (o.enough_solutions < 0) return bad("enough_solutions must be >= 0, got ", o.enough_solutions);
  if (o.max_iterations < 1) return bad("max_iterations must be >= 1, got ", o.max_iterations);
  if (!(o.time_budget_s > 0.0)) return bad("time_budget_s must be positive, got ", o.time_budget_s);
  if (o.num_threads < 0) return bad("num_threads must be >= 0, got ", o.num_threads);
  if (o.perturbations_per_seed < 0)
    return bad("perturbations_per_seed must be >= 0, got ", o.perturbations_per_seed);
  if (!(o.seed_perturbation >= 0.0) || !std::isfinite(o.seed_perturbation)) {
    return bad("seed_perturbation must be >= 0 and finite, got ", o.seed_perturbation);
  }
  if (!(o.unbounded_sampling_range > 0.0) || !std::isfinite(o.unbounded_sampling_range)) {
    return bad("unbounded_sampling_range must be positive and finite, got ",
               o.unbounded_sampling_range);
  }
  if (o.joint_weights.size() != 0) {
    if (o.joint_weights.size() != n) {
      return bad("joint_weights has size ", o.joint_weights.size(), "; the model has ", n, " DoFs");
    }
    for (int d = 0; d < n; ++d) {
      if (!(o.joint_weights[d] > 0.0) || !std::isfinite(o.joint_weights[d])) {
        return bad("joint_weights[", d, "] ('", model.dof_names[d],
                   "') must be positive and finite, got ", o.joint_weights[d]);
      }
    }
  }
  if (o.retract_config.size() != 0) {
    if (o.retract_config.size() != n) {
      return bad("retract_config has size ", o.retract_config.size(), "; the model has ", n,
                 " DoFs");
    }
    if (!o.retract_config.allFinite()) return bad("retract_config is not finite");
  }
  if (!(o.retract_gain >= 0.0 && o.retract_gain <= 1.0))
    return bad("retract_gain must be in [0, 1], got ", o.retract_gain);
  if (!(o.orientation_weight > 0.0) || !std::isfinite(o.orientation_weight)) {
    return bad("orientation_weight must be positive and finite, got ", o.orientation_weight);
  }
  if (!(o.initial_damping > 0.0) || !std::isfinite(o.initial_damping)) {
    return bad("initial_damping must be positive and finite, got ", o.initial_damping);
  }
  if (!(o.convergence_fraction > 0.0 && o.convergence_fraction <= 1.0)) {
    return bad("convergence_fraction must be in (0, 1], got ", o.convergence_fraction);
  }
  if (o.stall_iterations < 1) return bad("stall_iterations must be >= 1, got ", o.stall_iterations);
  if (!(o.stall_decrease >= 0.0 && o.stall_decrease < 1.0)) {
    return bad("stall_decrease must be in [0, 1), got ", o.stall_decrease);
  }
  if (!(o.unique_distance >= 0.0) || !std::isfinite(o.unique_distance)) {
    return bad("unique_distance must be >= 0 and finite, got ", o.unique_distance);
  }
  if (o.max_clusters < 0) return bad("max_clusters must be >= 0, got ", o.max_clusters);
  for (size_t k = 0; k < o.costs.size(); ++k) {
    if (o.costs[k] == nullptr) return bad("costs[", k, "] is null");
    if (o.costs[k]->num_residuals(model) < 0)
      return bad("costs[", k, "] ('", std::string(o.costs[k]->name()), "') has negative rows");
  }
  return absl::OkStatus();
}

absl::StatusOr<std::vector<IkResult>> SolveIk(const Model& model, std::span<const IkGoal> goals,
                                              const IkOptions& options, const StopCondition& stop) {
  return Solve(model, nullptr, goals, options, stop);
}

absl::StatusOr<std::vector<IkResult>> SolveVkcIk(const Vkc& vkc, std::span<const IkGoal> goals,
                                                 const IkOptions& options,
                                                 const StopCondition& stop) {
  return Solve(vkc.model, &vkc, goals, options, stop);
}

absl::StatusOr<IkGoal> MakeVkcGoal(const Vkc& vkc, const Eigen::VectorXd& q_O) {
  if (q_O.size() != vkc.num_object_dofs) {
    return absl::InvalidArgumentError(absl::StrCat("object values have size ", q_O.size(),
                                                   "; the VKC has ", vkc.num_object_dofs,
                                                   " object DoFs"));
  }
  IkGoal goal;
  int k = 0;
  for (int d = 0; d < vkc.num_dofs(); ++d) {
    if (vkc.dofs[d].part != VkcDof::Part::kObject) continue;
    const double v = q_O[k++];
    if (!std::isfinite(v) || v < vkc.model.lower[d] - 1e-9 || v > vkc.model.upper[d] + 1e-9) {
      return absl::InvalidArgumentError(absl::StrCat(
          "object DoF '", vkc.model.dof_names[d], "': value ", v, " is outside its limits [",
          vkc.model.lower[d], ", ", vkc.model.upper[d], "] (VKC convention)"));
    }
    goal.fixed_dofs.emplace_back(d, std::clamp(v, vkc.model.lower[d], vkc.model.upper[d]));
  }
  return goal;
}

absl::StatusOr<IkGoal> MakeVkcGoal(const Vkc& vkc,
                                   const std::map<std::string, double>& object_values) {
  AUTOMOMA_ASSIGN_OR_RETURN(Eigen::VectorXd q_O, ObjectValuesToVkc(vkc, object_values));
  return MakeVkcGoal(vkc, q_O);
}

absl::StatusOr<Eigen::VectorXd> RobotVectorToVkc(const Vkc& vkc, const Model& robot,
                                                 const Eigen::VectorXd& robot_values,
                                                 double object_value) {
  if (robot_values.size() != robot.num_dofs) {
    return absl::InvalidArgumentError(absl::StrCat("robot vector has size ", robot_values.size(),
                                                   "; the robot has ", robot.num_dofs, " DoFs"));
  }
  Eigen::VectorXd out(vkc.num_dofs());
  for (int d = 0; d < vkc.num_dofs(); ++d) {
    if (vkc.dofs[d].part == VkcDof::Part::kObject) {
      out[d] = object_value;
      continue;
    }
    const int r = robot.DofIndex(vkc.dofs[d].joint);
    if (r < 0) {
      return absl::InvalidArgumentError(absl::StrCat("VKC DoF '", vkc.dofs[d].joint,
                                                     "' is not a DoF of robot '", robot.name, "'"));
    }
    out[d] = robot_values[r];
  }
  return out;
}

}  // namespace automoma
