// tasks::PlanGeometricPath on the shared Franka at the cluttered table
// (tests/ik/cluttered_table.h, the scene of bench_plan_franka): RRT-Connect
// solve and simplification times, vertices, success, and an independent
// re-check of every returned path.
//
// Robot: franka_panda_curobo (fingers locked), BuildFreeHandVkc (7 DoFs),
// its validation context (MakeValidationContext: world + self under the
// mask). Problems: configurations uniform within the limits, kept when
// ValidateState passes; a pair is kept when ValidateSegment rejects the
// straight segment (no trivial problem). Fixed seed.
//
// Per problem, one thread: PlanGeometricPath (--budget s, --resolution m,
// --range, --simplify 0|1, seed = problem index). Times are the call's own
// solve_s and simplify_s. Check: ExactChecker::CheckMotion on a checker
// built here from the world and the context's self mask, at --check-res m,
// on every segment; start and goal exact.
//
// Run: build/bin/bench_geometric_path [--problems 30] [--budget 1.0]
//        [--resolution 0.01] [--check-res 0.0025] [--range 0] [--simplify 1] [--seed 1]
// Results: bench/RESULTS.md "Geometric paths (RRT-Connect over the validator)".

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "engine/tasks/free_hand_motion.h"
#include "engine/tasks/geometric_path.h"
#include "engine/validate/validator.h"
#include "tests/ik/cluttered_table.h"

namespace automoma {
namespace {

struct Args {
  int problems = 30;
  double budget = 1.0;
  double resolution = 0.01;
  double check_res = 0.0025;
  double range = 0.0;
  int simplify = 1;
  unsigned seed = 1;
};

Args ParseArgs(int argc, char** argv) {
  Args a;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    const char* v = argv[i + 1];
    if (k == "--problems")
      a.problems = std::atoi(v);
    else if (k == "--budget")
      a.budget = std::atof(v);
    else if (k == "--resolution")
      a.resolution = std::atof(v);
    else if (k == "--check-res")
      a.check_res = std::atof(v);
    else if (k == "--range")
      a.range = std::atof(v);
    else if (k == "--simplify")
      a.simplify = std::atoi(v);
    else if (k == "--seed")
      a.seed = static_cast<unsigned>(std::atoi(v));
    else {
      std::fprintf(stderr, "unknown flag %s\n", k.c_str());
      std::exit(2);
    }
  }
  return a;
}

template <typename T>
T OrDie(absl::StatusOr<T> v, const char* what) {
  if (!v.ok()) {
    std::fprintf(stderr, "%s: %s\n", what, std::string(v.status().message()).c_str());
    std::exit(1);
  }
  return *std::move(v);
}

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(std::min<double>(v.size() - 1, p * (v.size() - 1) + 0.5))];
}

}  // namespace
}  // namespace automoma

int main(int argc, char** argv) {
  using namespace automoma;
  const Args args = ParseArgs(argc, argv);
  const char* env = std::getenv("AUTOMOMA_SHARED_ASSETS");
  const std::string assets = env && *env ? env : AUTOMOMA_SHARED_ASSETS_DIR;
  if (!std::filesystem::exists(assets + "/franka_panda_curobo/franka_panda.urdf")) {
    std::printf("bench_geometric_path: skipped, %s/franka_panda_curobo not found\n",
                assets.c_str());
    return 0;
  }
  const RobotDescription franka = OrDie(testing::AssembleFranka(assets), "AssembleFranka");
  const auto vkc =
      OrDie(tasks::BuildFreeHandVkc(franka, Eigen::Isometry3d::Identity()), "BuildFreeHandVkc");
  const collision::CollisionWorld world = testing::ClutteredTable();
  const validate::ValidationContext ctx =
      OrDie(validate::MakeValidationContext(*vkc, &franka, &world), "MakeValidationContext");
  const collision::ExactChecker check = OrDie(
      collision::ExactChecker::Create(vkc->tree, vkc->model, world, &ctx.self_mask), "checker");

  const Model& m = vkc->model;
  validate::ValidationOptions vo;
  vo.motion_resolution = args.resolution;
  std::mt19937_64 rng(args.seed);
  Data data(m);
  auto free_config = [&] {
    for (;;) {
      Eigen::VectorXd q(m.num_dofs);
      for (int d = 0; d < m.num_dofs; ++d)
        q[d] = std::uniform_real_distribution<double>(m.lower[d], m.upper[d])(rng);
      if (validate::ValidateState(ctx, q, data, vo).valid) return q;
    }
  };
  std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>> problems;
  while (static_cast<int>(problems.size()) < args.problems) {
    Eigen::VectorXd s = free_config(), g = free_config();
    if (!validate::ValidateSegment(ctx, s, g, data, vo).valid) problems.emplace_back(s, g);
  }

  std::printf(
      "bench_geometric_path: Franka cluttered table, %d problems (straight segment invalid), "
      "budget %.2f s, motion_resolution %.4f m, range %g, simplify %d, check at %.4f m\n",
      args.problems, args.budget, args.resolution, args.range, args.simplify, args.check_res);
  std::vector<double> solve_ms, simplify_ms, total_ms, vertices;
  int ok = 0, valid = 0;
  collision::MotionCheckOptions mo;
  mo.resolution = args.check_res;
  for (int i = 0; i < args.problems; ++i) {
    tasks::GeometricPathOptions o;
    o.time_budget_s = args.budget;
    o.range = args.range;
    o.simplify = args.simplify != 0;
    o.seed = static_cast<uint64_t>(i);
    o.validation = vo;
    const auto t0 = std::chrono::steady_clock::now();
    const tasks::GeometricPath p =
        OrDie(tasks::PlanGeometricPath(ctx, problems[i].first, problems[i].second, o), "plan");
    const double wall =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (!p.ok) {
      std::printf("  problem %d: %s\n", i, p.message.c_str());
      continue;
    }
    ++ok;
    solve_ms.push_back(1e3 * p.solve_s);
    simplify_ms.push_back(1e3 * p.simplify_s);
    total_ms.push_back(wall);
    vertices.push_back(static_cast<double>(p.path.cols()));
    bool good =
        p.path.col(0) == problems[i].first && p.path.col(p.path.cols() - 1) == problems[i].second;
    for (int k = 0; good && k + 1 < p.path.cols(); ++k) {
      const collision::MotionCheckResult r =
          check.CheckMotion(p.path.col(k), p.path.col(k + 1), data, mo);
      good = !r.in_collision && !r.step_limited;
    }
    valid += good;
    if (!good) std::printf("  problem %d: path fails the independent check\n", i);
  }
  std::printf("solved %d/%d, independently valid %d/%d\n", ok, args.problems, valid, ok);
  std::printf("%-10s %10s %10s %10s\n", "ms", "median", "p95", "max");
  auto row = [](const char* name, const std::vector<double>& v) {
    std::printf("%-10s %10.2f %10.2f %10.2f\n", name, Percentile(v, 0.5), Percentile(v, 0.95),
                v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()));
  };
  row("solve", solve_ms);
  row("simplify", simplify_ms);
  row("call", total_ms);
  std::printf("vertices: median %.0f, max %.0f\n", Percentile(vertices, 0.5),
              vertices.empty() ? 0.0 : *std::max_element(vertices.begin(), vertices.end()));
  return 0;
}
