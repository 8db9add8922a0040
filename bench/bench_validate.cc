// Trajectory validation cost (engine/validate): summit_franka opening the
// wall_cabinet door, 21 waypoints from VKC IK by continuation (door 0 → 1
// rad, tests/trajopt/trajopt_test_util.h), a far box as the world. Every
// validation passes (the full pass is the worst case: no early exit).
//   BM_ValidationContext      MakeValidationContext (FCL geometry, 200-sample
//                             always-touching test, grasp probe)
//   BM_Validate/R             ValidateTrajectory, all checks, CheckMotion at
//                             resolution R/1000 m
//   BM_ValidateNoCollision    drift + limits only
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>

#include "engine/trajopt/trajopt.h"
#include "engine/validate/validator.h"
#include "tests/trajopt/trajopt_test_util.h"

namespace {

using namespace automoma;

struct Fixture {
  testing::Scenario s;
  Eigen::MatrixXd X;
  double dt = 0.5;
  collision::CollisionWorld world;
  validate::ValidationContext ctx;
};

const Fixture& Get() {
  static const Fixture* f = [] {
    auto r = testing::MakeScenario(AUTOMOMA_SOURCE_DIR, "wall_cabinet", "front_center", 0.0, 1.0);
    if (!r.ok()) {
      std::fprintf(stderr, "scenario: %s\n", r.status().ToString().c_str());
      std::exit(1);
    }
    auto* out = new Fixture{*std::move(r), {}, 0.5, {}, {}};
    const Vkc& vkc = *out->s.vkc;
    out->X.resize(vkc.num_dofs(), 21);
    Eigen::VectorXd x = out->s.start;
    for (int k = 0; k < 21; ++k) {
      x.tail(vkc.num_object_dofs) = *ObjectValuesToVkc(vkc, {{out->s.task_joint, 0.05 * k}});
      if (!testing::VkcChainIk(vkc, out->s.weights, x)) std::exit(1);
      out->X.col(k) = x;
    }
    Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
    X_WB.translation() = Eigen::Vector3d(-1.5, 0.0, 0.5);
    out->world.AddBox("far_box", {0.3, 0.3, 0.3}, X_WB);
    auto ctx = validate::MakeValidationContext(vkc, &out->s.robot, &out->world);
    if (!ctx.ok()) std::exit(1);
    out->ctx = *std::move(ctx);
    const validate::ValidationReport rep = validate::ValidateTrajectory(out->ctx, out->X, out->dt);
    if (!rep.valid) {
      std::fprintf(stderr, "reference trajectory invalid: %s\n", rep.message.c_str());
      std::exit(1);
    }
    return out;
  }();
  return *f;
}

void BM_ValidationContext(benchmark::State& state) {
  const Fixture& f = Get();
  for (auto _ : state) {
    auto ctx = validate::MakeValidationContext(*f.s.vkc, &f.s.robot, &f.world);
    benchmark::DoNotOptimize(ctx);
  }
}
BENCHMARK(BM_ValidationContext)->Unit(benchmark::kMillisecond);

void BM_Validate(benchmark::State& state) {
  const Fixture& f = Get();
  validate::ValidationOptions o;
  o.motion_resolution = state.range(0) / 1000.0;
  for (auto _ : state) {
    validate::ValidationReport r = validate::ValidateTrajectory(f.ctx, f.X, f.dt, o);
    benchmark::DoNotOptimize(r);
  }
  state.counters["waypoints"] = static_cast<double>(f.X.cols());
  state.counters["poses"] = validate::ValidateTrajectory(f.ctx, f.X, f.dt, o).poses_checked;
}
BENCHMARK(BM_Validate)->Arg(20)->Arg(10)->Arg(5)->Unit(benchmark::kMillisecond);

void BM_ValidateNoCollision(benchmark::State& state) {
  const Fixture& f = Get();
  validate::ValidationOptions o;
  o.check_collision = false;
  for (auto _ : state) {
    validate::ValidationReport r = validate::ValidateTrajectory(f.ctx, f.X, f.dt, o);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_ValidateNoCollision)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
