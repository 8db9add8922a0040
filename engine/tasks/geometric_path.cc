#include "engine/tasks/geometric_path.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <numbers>
#include <queue>
#include <utility>
#include <vector>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "engine/common/limits.h"

namespace automoma::tasks {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using Clock = std::chrono::steady_clock;

constexpr double kPi = std::numbers::pi;
constexpr int kMaxSimplifyRounds = 20;
constexpr unsigned kBSplineSteps = 3;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// 32-bit seed of RNG stream k of a call (splitmix64 of seed and k: nearby
// seeds and streams give unrelated sequences).
std::uint_fast32_t StreamSeed(uint64_t seed, uint64_t k) {
  uint64_t z = seed + 0x9e3779b97f4a7c15ull * (k + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  z ^= z >> 31;
  return static_cast<std::uint_fast32_t>(z & 0xffffffffu);
}

// The OMPL classes that draw random numbers, each with its rng_ (protected)
// seeded for this call instead of from OMPL's process-wide seed sequence.
class SeededSampler final : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint_fast32_t seed)
      : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

class SeededRRTConnect final : public og::RRTConnect {
 public:
  SeededRRTConnect(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed)
      : og::RRTConnect(si) {
    rng_.setLocalSeed(seed);
  }
};

class SeededSimplifier final : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed)
      : og::PathSimplifier(si) {
    rng_.setLocalSeed(seed);
  }
};

// OMPL prints an INFO line per solve by default; a server plans thousands.
void QuietOmplOnce() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (ompl::msg::getLogLevel() < ompl::msg::LOG_WARN) ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  });
}

// The validator's checks as OMPL sees them (one per call: the planner and
// the simplifier run in the calling thread, so the scratch is not shared).
class ExactChecks {
 public:
  ExactChecks(const validate::ValidationContext& ctx, const validate::ValidationOptions& options)
      : ctx_(ctx),
        options_(options),
        model_(ctx.vkc->model),
        data_(model_),
        a_(model_.num_dofs),
        b_(model_.num_dofs) {}

  bool StateValid(const ob::State* s) {
    ++states_checked_;
    Copy(s, a_);
    return validate::ValidateState(ctx_, a_, data_, options_).valid;
  }
  bool MotionValid(const ob::State* s0, const ob::State* s1) {
    ++motions_checked_;
    Copy(s0, a_);
    Copy(s1, b_);
    return SegmentValid(a_, b_);
  }
  // The motion check on vectors (also the straight start → goal test).
  bool SegmentValid(const Eigen::VectorXd& x0, const Eigen::VectorXd& x1) {
    for (int d = 0; d < model_.num_dofs; ++d) {
      if (model_.dof_type[d] == JointType::kContinuous && !(std::abs(x1[d] - x0[d]) < kPi)) {
        return false;  // the validator would unwrap it the other way round
      }
    }
    return validate::ValidateSegment(ctx_, x0, x1, data_, options_).valid;
  }
  int states_checked() const { return states_checked_; }
  int motions_checked() const { return motions_checked_; }

 private:
  void Copy(const ob::State* s, Eigen::VectorXd& x) const {
    const double* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
    for (int d = 0; d < model_.num_dofs; ++d) x[d] = v[d];
  }

  const validate::ValidationContext& ctx_;
  const validate::ValidationOptions& options_;
  const Model& model_;
  Data data_;
  Eigen::VectorXd a_, b_;
  int states_checked_ = 0, motions_checked_ = 0;
};

class ExactMotionValidator final : public ob::MotionValidator {
 public:
  ExactMotionValidator(const ob::SpaceInformationPtr& si, ExactChecks& checks)
      : ob::MotionValidator(si), checks_(checks) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = checks_.MotionValid(s1, s2);
    (ok ? valid_ : invalid_)++;
    return ok;
  }
  // The planners used here never ask for the last valid state; when one
  // does, s1 (valid) is a correct if conservative answer.
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    if (checkMotion(s1, s2)) return true;
    if (last_valid.first != nullptr) si_->copyState(last_valid.first, s1);
    last_valid.second = 0.0;
    return false;
  }

 private:
  ExactChecks& checks_;
};

// Bounds of the state space (header comment); `goal` gets its continuous
// DoFs unwrapped to within π of the start.
ob::RealVectorBounds StateBounds(const validate::ValidationContext& ctx,
                                 const Eigen::VectorXd& start, Eigen::VectorXd& goal) {
  const Vkc& vkc = *ctx.vkc;
  const Model& model = vkc.model;
  const int n = model.num_dofs;
  // The scene's x/y extent in the robot root frame (where base_x/base_y live).
  std::optional<Eigen::AlignedBox3d> box_R;
  if (ctx.scene_bounds_W.has_value() && !ctx.scene_bounds_W->isEmpty() && vkc.num_base_dofs >= 2) {
    const Eigen::Isometry3d X_RW = vkc.X_W_robot_root.inverse();
    box_R.emplace();
    for (int c = 0; c < 8; ++c) {
      box_R->extend(X_RW *
                    ctx.scene_bounds_W->corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
    }
  }
  ob::RealVectorBounds bounds(n);
  for (int d = 0; d < n; ++d) {
    double lo = model.lower[d], hi = model.upper[d];
    if (model.dof_type[d] == JointType::kContinuous) {
      goal[d] = start[d] + std::remainder(goal[d] - start[d], 2.0 * kPi);
      lo = start[d] - kPi;
      hi = start[d] + kPi;
    } else {
      if (box_R.has_value() && d < 2) {
        if (!std::isfinite(lo)) lo = box_R->min()[d];
        if (!std::isfinite(hi)) hi = box_R->max()[d];
      }
      if (!std::isfinite(lo)) lo = std::min(start[d], goal[d]) - kUnboundedMargin;
      if (!std::isfinite(hi)) hi = std::max(start[d], goal[d]) + kUnboundedMargin;
    }
    // Start and goal may sit on a limit within limit_tolerance; OMPL drops
    // a start outside the bounds.
    lo = std::min({lo, start[d], goal[d]});
    hi = std::max({hi, start[d], goal[d]});
    if (!(hi > lo)) hi = lo + 1e-9;  // a DoF held in place: OMPL needs low < high
    bounds.setLow(d, lo);
    bounds.setHigh(d, hi);
  }
  return bounds;
}

absl::Status CheckPlanInput(const validate::ValidationContext& ctx, const Eigen::VectorXd& start,
                            const Eigen::VectorXd& goal, const GeometricPathOptions& options) {
  if (ctx.vkc == nullptr) {
    return absl::InvalidArgumentError("PlanGeometricPath: the validation context has no VKC");
  }
  const int n = ctx.vkc->num_dofs();
  if (start.size() != n || goal.size() != n) {
    return absl::InvalidArgumentError(
        absl::StrFormat("PlanGeometricPath: start has size %d and goal %d, the VKC has %d DoFs",
                        start.size(), goal.size(), n));
  }
  if (!start.allFinite() || !goal.allFinite()) {
    return absl::InvalidArgumentError("PlanGeometricPath: start or goal is not finite");
  }
  if (!(options.time_budget_s > 0) || !std::isfinite(options.time_budget_s)) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "PlanGeometricPath: time_budget_s = %g is not positive and finite", options.time_budget_s));
  }
  if (!(options.range >= 0) || !std::isfinite(options.range)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("PlanGeometricPath: range = %g is not ≥ 0 and finite", options.range));
  }
  if (!(options.validation.motion_resolution > 0) ||
      !std::isfinite(options.validation.motion_resolution)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("PlanGeometricPath: validation.motion_resolution = %g is not positive",
                        options.validation.motion_resolution));
  }
  return absl::OkStatus();
}

std::string StopMessage(StopReason reason, const char* when) {
  return absl::StrCat(reason == StopReason::kCancelled ? "cancelled" : "deadline passed", " ",
                      when);
}

Eigen::MatrixXd ToMatrix(const og::PathGeometric& path, int n) {
  Eigen::MatrixXd P(n, static_cast<Eigen::Index>(path.getStateCount()));
  for (size_t k = 0; k < path.getStateCount(); ++k) {
    const double* v = path.getState(k)->as<ob::RealVectorStateSpace::StateType>()->values;
    for (int d = 0; d < n; ++d) P(d, static_cast<Eigen::Index>(k)) = v[d];
  }
  return P;
}

// Shortcut and vertex reduction to a fixed point, then B-spline smoothing;
// stops between steps when `done` says so.
void Simplify(SeededSimplifier& simplifier, og::PathGeometric& path,
              const ob::PlannerTerminationCondition& done) {
  for (int round = 0; round < kMaxSimplifyRounds && !done(); ++round) {
    const bool shortcut = simplifier.shortcutPath(path);
    if (done()) return;
    const bool reduced = simplifier.reduceVertices(path);
    if (!shortcut && !reduced) break;
  }
  if (done()) return;
  simplifier.smoothBSpline(path, kBSplineSteps, path.length() / 100.0);
}

}  // namespace

absl::StatusOr<GeometricPath> PlanGeometricPath(const validate::ValidationContext& context,
                                                const Eigen::VectorXd& start,
                                                const Eigen::VectorXd& goal,
                                                const GeometricPathOptions& options,
                                                const StopCondition& stop) {
  if (absl::Status s = CheckPlanInput(context, start, goal, options); !s.ok()) return s;
  GeometricPath out;
  if (const StopReason r = stop.Check(); r != StopReason::kNone) {
    out.message = StopMessage(r, "before planning");
    return out;
  }
  const Model& model = context.vkc->model;
  const int n = model.num_dofs;
  Eigen::VectorXd target = goal;  // continuous DoFs unwrapped by StateBounds
  const ob::RealVectorBounds bounds = StateBounds(context, start, target);

  ExactChecks checks(context, options.validation);
  {
    Data data(model);
    const validate::ValidationReport s =
        validate::ValidateState(context, start, data, options.validation);
    if (!s.valid) {
      out.message = absl::StrCat("start invalid: ", s.message);
      return out;
    }
    const validate::ValidationReport g =
        validate::ValidateState(context, target, data, options.validation);
    if (!g.valid) {
      out.message = absl::StrCat("goal invalid: ", g.message);
      return out;
    }
  }
  const auto t_solve = Clock::now();
  if (checks.SegmentValid(start, target)) {
    out.ok = true;
    out.message = "straight segment valid";
    out.path.resize(n, 2);
    out.path << start, target;
    out.solve_s = Seconds(t_solve);
    return out;
  }

  QuietOmplOnce();
  auto space = std::make_shared<ob::RealVectorStateSpace>(n);
  space->setBounds(bounds);
  auto sampler_streams = std::make_shared<uint64_t>(0);
  const uint64_t seed = options.seed;
  space->setStateSamplerAllocator([seed, sampler_streams](const ob::StateSpace* s) {
    return std::make_shared<SeededSampler>(s, StreamSeed(seed, 16 + (*sampler_streams)++));
  });
  og::SimpleSetup ss(space);
  const ob::SpaceInformationPtr& si = ss.getSpaceInformation();
  ss.setStateValidityChecker([&checks](const ob::State* s) { return checks.StateValid(s); });
  si->setMotionValidator(std::make_shared<ExactMotionValidator>(si, checks));
  auto planner = std::make_shared<SeededRRTConnect>(si, StreamSeed(seed, 0));
  if (options.range > 0) planner->setRange(options.range);
  ss.setPlanner(planner);
  ob::ScopedState<> s0(space), s1(space);
  for (int d = 0; d < n; ++d) {
    s0[d] = start[d];
    s1[d] = target[d];
  }
  ss.setStartAndGoalStates(s0, s1);
  ss.setup();

  const StopCondition solve_stop = stop.WithBudget(options.time_budget_s);
  const ob::PlannerTerminationCondition solve_done(
      [&solve_stop] { return solve_stop.ShouldStop(); });
  const ob::PlannerStatus status = ss.solve(solve_done);
  out.solve_s = Seconds(t_solve);
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    const StopReason r = stop.Check();
    out.message =
        r != StopReason::kNone
            ? StopMessage(r, absl::StrFormat("after %.3g s of RRT-Connect", out.solve_s).c_str())
            : absl::StrFormat(
                  "no path within %g s (RRT-Connect: %s; %d states, %d motions checked)",
                  options.time_budget_s, status.asString(), checks.states_checked(),
                  checks.motions_checked());
    return out;
  }
  og::PathGeometric path = ss.getSolutionPath();
  if (options.simplify) {
    const auto t_simplify = Clock::now();
    SeededSimplifier simplifier(si, StreamSeed(seed, 1));
    const StopCondition simplify_stop = stop.WithBudget(options.time_budget_s);
    const ob::PlannerTerminationCondition simplify_done(
        [&simplify_stop] { return simplify_stop.ShouldStop(); });
    Simplify(simplifier, path, simplify_done);
    out.simplify_s = Seconds(t_simplify);
  }
  out.path = ToMatrix(path, n);
  // OMPL copies the start and goal states it was given; pin them anyway.
  out.path.col(0) = start;
  out.path.col(out.path.cols() - 1) = target;
  out.ok = true;
  out.message = absl::StrFormat(
      "RRT-Connect %.3g s, simplify %.3g s: %d vertices (%d states, %d motions checked)",
      out.solve_s, out.simplify_s, static_cast<int>(out.path.cols()), checks.states_checked(),
      checks.motions_checked());
  return out;
}

absl::StatusOr<Eigen::MatrixXd> ResamplePath(const Eigen::MatrixXd& path, int T,
                                             const Eigen::VectorXd& weights) {
  const int n = static_cast<int>(path.rows());
  const int V = static_cast<int>(path.cols());  // K + 1 vertices
  if (n == 0 || V == 0) return absl::InvalidArgumentError("ResamplePath: empty path");
  if (!path.allFinite()) return absl::InvalidArgumentError("ResamplePath: non-finite path entry");
  if (T < 2 || T > limits::kMaxTrajectorySamples) {
    return absl::InvalidArgumentError(
        absl::StrFormat("ResamplePath: T = %d is outside [2, %d] (kMaxTrajectorySamples)", T,
                        limits::kMaxTrajectorySamples));
  }
  Eigen::VectorXd w = Eigen::VectorXd::Ones(n);
  if (weights.size() != 0) {
    if (weights.size() != n) {
      return absl::InvalidArgumentError(
          absl::StrFormat("ResamplePath: %d weights for a path of %d DoFs", weights.size(), n));
    }
    for (int i = 0; i < n; ++i) {
      if (!(weights[i] > 0) || !std::isfinite(weights[i])) {
        return absl::InvalidArgumentError(absl::StrFormat(
            "ResamplePath: weight %d = %g is not positive and finite", i, weights[i]));
      }
    }
    w = weights;
  }
  const int K = V - 1;
  std::vector<double> length(K);
  double total = 0.0;
  for (int k = 0; k < K; ++k) {
    length[k] = (w.array() * (path.col(k + 1) - path.col(k)).array()).matrix().norm();
    total += length[k];
  }
  Eigen::MatrixXd out(n, T);
  if (K == 0) {  // one point: T copies
    for (int j = 0; j < T; ++j) out.col(j) = path.col(0);
    return out;
  }
  if (T >= V) {
    // m[k] columns inside segment k; each extra goes where the spacing
    // L_k / (m_k + 1) is largest (ties: the earlier segment).
    std::vector<int> m(K, 0);
    auto wider = [&](int a, int b) {  // priority: larger spacing first, then lower index
      const double sa = length[a] / (m[a] + 1), sb = length[b] / (m[b] + 1);
      return sa != sb ? sa < sb : a > b;
    };
    std::priority_queue<int, std::vector<int>, decltype(wider)> queue(wider);
    for (int k = 0; k < K; ++k) queue.push(k);
    for (int e = 0; e < T - V; ++e) {
      const int k = queue.top();
      queue.pop();
      ++m[k];
      queue.push(k);
    }
    int c = 0;
    for (int k = 0; k < K; ++k) {
      out.col(c++) = path.col(k);
      for (int j = 1; j <= m[k]; ++j) {
        const double f = static_cast<double>(j) / (m[k] + 1);
        out.col(c++) = path.col(k) + f * (path.col(k + 1) - path.col(k));
      }
    }
    out.col(c) = path.col(K);
    return out;
  }
  // Fewer columns than vertices: uniform in arc length.
  out.col(0) = path.col(0);
  int k = 0;
  double s_k = 0.0;  // arc length at vertex k
  for (int j = 1; j + 1 < T; ++j) {
    const double s = total * j / (T - 1);
    while (k + 1 < K && s_k + length[k] < s) s_k += length[k++];
    const double f = length[k] > 0 ? std::clamp((s - s_k) / length[k], 0.0, 1.0) : 0.0;
    out.col(j) = path.col(k) + f * (path.col(k + 1) - path.col(k));
  }
  out.col(T - 1) = path.col(K);
  return out;
}

Eigen::MatrixXd DensifyPath(const Eigen::MatrixXd& path, double max_step) {
  const Eigen::Index n = path.rows(), V = path.cols();
  const Eigen::MatrixXd empty(n, 0);
  if (!(max_step > 0) || !std::isfinite(max_step) || !path.allFinite() || V == 0) return empty;
  std::vector<int64_t> pieces(V > 0 ? V - 1 : 0);
  int64_t columns = 1;
  for (Eigen::Index k = 0; k + 1 < V; ++k) {
    const double step = (path.col(k + 1) - path.col(k)).cwiseAbs().maxCoeff();
    const double wanted = std::max(1.0, std::ceil(step / max_step));
    if (!(wanted <= static_cast<double>(limits::kMaxTrajectorySamples))) return empty;
    pieces[k] = static_cast<int64_t>(wanted);
    columns += pieces[k];
    if (columns > limits::kMaxTrajectorySamples) return empty;
  }
  Eigen::MatrixXd out(n, columns);
  Eigen::Index c = 0;
  for (Eigen::Index k = 0; k + 1 < V; ++k) {
    out.col(c++) = path.col(k);
    for (int64_t j = 1; j < pieces[k]; ++j) {
      const double f = static_cast<double>(j) / static_cast<double>(pieces[k]);
      out.col(c++) = path.col(k) + f * (path.col(k + 1) - path.col(k));
    }
  }
  out.col(c) = path.col(V - 1);
  return out;
}

}  // namespace automoma::tasks
