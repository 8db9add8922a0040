// Trajectory optimization throughput and success: summit_franka
// opens the wall-cabinet door (configs/objects/wall_cabinet.yaml, grasp
// front_center, door φ 0 → 1.0 rad), 11-DoF VKC, T = 32 waypoints,
// dt = 0.15 s, fixed start and goal (closed-chain configurations from an LM
// IK on the VKC, goal by continuation in φ; P problems from P IK seeds).
//
// Solvers on the SAME problems in the same run:
//   banded_lm     Levenberg–Marquardt, block-banded Cholesky (the default)
//   lbfgs_100     projected L-BFGS, 100 iterations (cuRobo's budget)
//   lbfgs_300     projected L-BFGS, 300 iterations
// Each problem is solved alone (one OptimizeTrajectories call, 1 thread, one
// seed, time scaling + resampling at 20 ms included), `--repeats` times;
// latency = wall time of the call. "valid" re-checks every waypoint
// independently (FK of the original object's world-fixed link through the
// VKC, ObjectLinkPose) against the strict thresholds 1 mm / 0.01 rad.
// Then the whole set as one batch on `--threads` threads (plans/s).
//
// Run: build/bin/bench_trajopt [--problems 32] [--repeats 5] [--threads 2]

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numeric>
#include <string>
#include <vector>

#include "engine/trajopt/trajopt.h"
#include "tests/trajopt/trajopt_test_util.h"

namespace {

using namespace automoma;
using namespace automoma::trajopt;
using Clock = std::chrono::steady_clock;

struct Config {
  std::string name;
  TrajoptOptions options;
};

struct Stats {
  std::vector<double> ms;
  int success = 0, valid = 0, runs = 0;
  long iterations = 0;
  double worst_chain_mm = 0.0;
};

double Percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const double idx = p * (v.size() - 1);
  const size_t lo = static_cast<size_t>(idx);
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (idx - lo) * (v[hi] - v[lo]);
}

bool IndependentlyValid(const Vkc& vkc, const Eigen::Isometry3d& X_WO, int body,
                        const Eigen::MatrixXd& X, double* worst_mm) {
  Data data(vkc.model);
  bool ok = true;
  for (int t = 0; t < X.cols(); ++t) {
    ForwardKinematics(vkc.model, data, X.col(t), vkc.X_W_robot_root);
    const Eigen::Isometry3d P = ObjectLinkPose(vkc, data, body);
    const double d = (P.translation() - X_WO.translation()).norm();
    const double th = Eigen::AngleAxisd(P.linear().transpose() * X_WO.linear()).angle();
    *worst_mm = std::max(*worst_mm, 1e3 * d);
    ok &= d <= 1e-3 && th <= 0.01;
    for (int i = 0; i < vkc.num_dofs(); ++i)
      ok &= X(i, t) >= vkc.model.lower[i] && X(i, t) <= vkc.model.upper[i];
  }
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  int num_problems = 32, repeats = 5, threads = 2;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--problems")) num_problems = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--repeats")) repeats = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--threads")) threads = std::atoi(argv[i + 1]);
  }
  // Problems: one VKC, P start configurations (IK seeds), goals by continuation.
  std::vector<TrajoptProblem> problems;
  std::shared_ptr<const Vkc> vkc;
  Eigen::Isometry3d X_WO;
  RobotDescription robot;
  std::string fixed_link;
  for (unsigned seed = 1;
       static_cast<int>(problems.size()) < num_problems && seed < 10u * num_problems; ++seed) {
    auto s =
        testing::MakeScenario(AUTOMOMA_SOURCE_DIR, "wall_cabinet", "front_center", 0.0, 1.0, seed);
    if (!s.ok()) continue;
    if (vkc == nullptr) {
      vkc = s->vkc;
      X_WO = s->X_WO;
      robot = s->robot;
      fixed_link = s->object.fixed_link;
    }
    problems.push_back(TrajoptProblem::ToConfiguration(s->start, s->goal));
  }
  if (vkc == nullptr) {
    std::fprintf(stderr, "no scenario\n");
    return 1;
  }
  const int body = vkc->ObjectLinkIndex(fixed_link);
  auto dofs = MakeVkcDofVectors(*vkc, robot);
  if (!dofs.ok()) return 1;

  TrajoptOptions base;
  SetDofVectors(*dofs, base);
  base.num_seeds = 1;
  std::vector<Config> configs;
  configs.push_back({"banded_lm", base});
  {
    TrajoptOptions o = base;
    o.solver = TrajoptSolver::kLbfgs;
    o.lbfgs.max_iterations = 100;
    configs.push_back({"lbfgs_100", o});
    o.lbfgs.max_iterations = 300;
    configs.push_back({"lbfgs_300", o});
  }

  std::printf(
      "summit_franka + wall_cabinet door, phi 0 -> 1.0 rad, %d-DoF VKC, T = %d, dt = %.2f s, %zu "
      "problems, "
      "%d repeats\n\n",
      vkc->num_dofs(), base.num_waypoints, base.dt, problems.size(), repeats);
  std::printf("%-10s %8s %8s %9s %9s %9s %9s %10s %9s %12s\n", "solver", "success", "valid",
              "median_ms", "mean_ms", "p95_ms", "plans/s", "iters/plan", "ms/iter", "chain_mm_max");
  std::vector<Stats> all(configs.size());
  for (size_t c = 0; c < configs.size(); ++c) {
    Stats& st = all[c];
    for (int rep = 0; rep < repeats; ++rep) {
      for (const TrajoptProblem& p : problems) {
        const auto t0 = Clock::now();
        auto r =
            OptimizeTrajectories(*vkc, std::span<const TrajoptProblem>(&p, 1), configs[c].options);
        const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        if (!r.ok()) {
          std::fprintf(stderr, "%s\n", std::string(r.status().message()).c_str());
          return 1;
        }
        const TrajoptResult& res = (*r)[0];
        st.ms.push_back(ms);
        ++st.runs;
        st.iterations += res.iterations;
        if (res.outcome == TrajoptOutcome::kSuccess) ++st.success;
        if (IndependentlyValid(*vkc, X_WO, body, res.waypoints, &st.worst_chain_mm)) ++st.valid;
      }
    }
    const double mean = std::accumulate(st.ms.begin(), st.ms.end(), 0.0) / st.ms.size();
    std::printf("%-10s %7.1f%% %7.1f%% %9.2f %9.2f %9.2f %9.1f %10.1f %9.3f %12.4f\n",
                configs[c].name.c_str(), 100.0 * st.success / st.runs, 100.0 * st.valid / st.runs,
                Percentile(st.ms, 0.5), mean, Percentile(st.ms, 0.95), 1e3 / mean,
                static_cast<double>(st.iterations) / st.runs,
                mean / std::max(1.0, static_cast<double>(st.iterations) / st.runs),
                st.worst_chain_mm);
  }
  const double lm_med = Percentile(all[0].ms, 0.5);
  for (size_t c = 1; c < configs.size(); ++c) {
    std::printf("ratio %s / banded_lm: median time %.2fx, success %.1f%% vs %.1f%%\n",
                configs[c].name.c_str(), Percentile(all[c].ms, 0.5) / lm_med,
                100.0 * all[c].success / all[c].runs, 100.0 * all[0].success / all[0].runs);
  }

  // Batch: every problem in one call.
  std::printf("\nbatch of %zu problems in one call, %d threads:\n", problems.size(), threads);
  for (const Config& c : configs) {
    TrajoptOptions o = c.options;
    o.num_threads = threads;
    double best = 1e300;
    int ok = 0;
    for (int rep = 0; rep < repeats; ++rep) {
      const auto t0 = Clock::now();
      auto r = OptimizeTrajectories(*vkc, problems, o);
      const double s = std::chrono::duration<double>(Clock::now() - t0).count();
      best = std::min(best, s);
      ok = 0;
      for (const TrajoptResult& res : *r) ok += res.outcome == TrajoptOutcome::kSuccess;
    }
    std::printf("  %-10s best of %d: %.1f ms, %.1f plans/s, %d/%zu success\n", c.name.c_str(),
                repeats, best * 1e3, problems.size() / best, ok, problems.size());
  }
  return 0;
}
