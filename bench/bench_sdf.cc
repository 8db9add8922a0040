// ESDF benchmarks: build time for a kitchen-size box (5 m cube at 2 cm =
// 250³ voxels, the paper's reference size) and trilinear query throughput.
//
//   build/bin/bench_sdf                      # all
//   build/bin/bench_sdf --benchmark_filter=Build
//
// The scene is a kitchen made of primitives: floor, three walls, a counter
// run with an island, wall cabinets, a fridge, a table with four cylinder
// legs, two chairs and a stool (28 shapes, some rotated).

#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <thread>
#include <vector>

#include "engine/sdf/esdf.h"
#include "engine/sdf/esdf_query.h"

namespace automoma::sdf {
namespace {

Geometry Box(double x, double y, double z) {
  Geometry g;
  g.kind = Geometry::Kind::kBox;
  g.box_size = Eigen::Vector3d(x, y, z);
  return g;
}
Geometry Cylinder(double r, double length) {
  Geometry g;
  g.kind = Geometry::Kind::kCylinder;
  g.radius = r;
  g.length = length;
  return g;
}
Eigen::Isometry3d At(double x, double y, double z, double yaw = 0.0) {
  return Eigen::Translation3d(x, y, z) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
}

// Box: [−2.5, 2.5]² × [0, 5] m.
std::vector<EsdfShape> Kitchen() {
  std::vector<EsdfShape> s;
  auto add = [&](const Geometry& g, const Eigen::Isometry3d& X) { s.push_back({g, X, nullptr}); };
  add(Box(5.0, 5.0, 0.1), At(0, 0, -0.03));       // floor
  add(Box(5.0, 0.12, 2.7), At(0, 2.4, 1.35));     // back wall
  add(Box(0.12, 5.0, 2.7), At(-2.4, 0, 1.35));    // left wall
  add(Box(0.12, 3.0, 2.7), At(2.4, -1.0, 1.35));  // right wall (door gap)
  for (int i = 0; i < 4; ++i)
    add(Box(0.6, 0.62, 0.88), At(-1.8 + 0.61 * i, 2.0, 0.44));  // counters
  add(Box(2.5, 0.66, 0.04), At(-0.9, 2.0, 0.9));                // worktop
  for (int i = 0; i < 3; ++i)
    add(Box(0.6, 0.35, 0.7), At(-1.8 + 0.61 * i, 2.15, 1.85));  // wall cabinets
  add(Box(0.62, 2.0, 0.88), At(-2.0, 0.4, 0.44));               // side counter run
  add(Box(0.9, 1.8, 0.92), At(0.6, 0.2, 0.46, 0.1));            // island
  add(Box(0.7, 0.7, 1.9), At(1.9, 2.0, 0.95));                  // fridge
  add(Box(1.4, 0.85, 0.04), At(0.5, -1.5, 0.74, 0.3));          // table top
  for (int i = 0; i < 4; ++i) {                                 // table legs
    const double sx = (i & 1) ? 0.62 : -0.62, sy = (i & 2) ? 0.36 : -0.36;
    const Eigen::Vector3d p = At(0.5, -1.5, 0, 0.3) * Eigen::Vector3d(sx, sy, 0.36);
    add(Cylinder(0.025, 0.72), At(p.x(), p.y(), p.z()));
  }
  for (int c = 0; c < 2; ++c) {  // chairs
    const double x = -0.3 + 1.6 * c, yaw = c == 0 ? 0.2 : -2.9;
    add(Box(0.45, 0.45, 0.04), At(x, -1.6, 0.45, yaw));
    add(Box(0.45, 0.04, 0.5), At(x, -1.6, 0.45, yaw) * At(0, -0.21, 0.25));
    add(Cylinder(0.02, 0.45), At(x, -1.6, 0.225));
  }
  add(Cylinder(0.18, 0.65), At(-0.8, -0.4, 0.325));  // stool
  return s;
}

const Eigen::Vector3d kMin(-2.5, -2.5, 0.0), kMax(2.5, 2.5, 5.0);
constexpr double kResolution = 0.02;

void BM_BuildEsdf_Kitchen250(benchmark::State& state) {
  const std::vector<EsdfShape> shapes = Kitchen();
  EsdfOptions options;
  options.num_threads = static_cast<int>(state.range(0));
  std::int64_t voxels = 0;
  for (auto _ : state) {
    auto esdf = BuildEsdf(shapes, kMin, kMax, kResolution, options);
    if (!esdf.ok()) state.SkipWithError(std::string(esdf.status().message()).c_str());
    voxels = esdf->spec().size();
    benchmark::DoNotOptimize(esdf->values().data());
  }
  state.counters["voxels"] = static_cast<double>(voxels);
  state.counters["shapes"] = static_cast<double>(shapes.size());
  state.counters["voxels/s"] = benchmark::Counter(static_cast<double>(voxels),
                                                  benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_BuildEsdf_Kitchen250)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->UseRealTime();

// The two stages separately, single-threaded.
void BM_Voxelize_Kitchen250(benchmark::State& state) {
  const std::vector<EsdfShape> shapes = Kitchen();
  const GridSpec spec = *MakeGridSpec(kMin, kMax, kResolution);
  for (auto _ : state) {
    OccupancyGrid grid(spec, 0);
    for (const EsdfShape& s : shapes) (void)MarkShape(s, &grid);
    benchmark::DoNotOptimize(grid.data.data());
  }
}
BENCHMARK(BM_Voxelize_Kitchen250)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();

void BM_ComputeEsdf_Kitchen250(benchmark::State& state) {
  const std::vector<EsdfShape> shapes = Kitchen();
  OccupancyGrid grid(*MakeGridSpec(kMin, kMax, kResolution), 0);
  for (const EsdfShape& s : shapes) (void)MarkShape(s, &grid);
  std::int64_t occupied = 0;
  for (auto v : grid.data) occupied += v;
  for (auto _ : state) {
    auto esdf = ComputeEsdf(grid, static_cast<int>(state.range(0)));
    benchmark::DoNotOptimize(esdf->values().data());
  }
  state.counters["occupied"] = static_cast<double>(occupied);
}
BENCHMARK(BM_ComputeEsdf_Kitchen250)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->UseRealTime();

// Query throughput. Points uniform in the whole 5 m box (cache-hostile: the
// field is 62.5 MB) or in a 1 m box (what one robot's spheres touch).
const Esdf& KitchenEsdf() {
  static const Esdf* esdf = new Esdf(*BuildEsdf(Kitchen(), kMin, kMax, kResolution));
  return *esdf;
}

std::vector<double> RandomPoints(std::int64_t n, const Eigen::Vector3d& lo,
                                 const Eigen::Vector3d& hi, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<double> p(3 * n);
  for (std::int64_t i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) {
      p[3 * i + a] = std::uniform_real_distribution<double>(lo[a], hi[a])(rng);
    }
  }
  return p;
}

void BM_QueryBatch(benchmark::State& state) {
  const Esdf& esdf = KitchenEsdf();
  const EsdfView view = esdf.view();
  const bool local = state.range(0) != 0;
  const bool with_gradient = state.range(1) != 0;
  constexpr std::int64_t kN = 1 << 20;
  const Eigen::Vector3d lo = local ? Eigen::Vector3d(0.0, 1.0, 0.5) : kMin;
  const Eigen::Vector3d hi = local ? Eigen::Vector3d(1.0, 2.0, 1.5) : kMax;
  const std::vector<double> points = RandomPoints(kN, lo, hi, 17 + state.thread_index());
  std::vector<double> distance(kN), gradient(3 * kN);
  for (auto _ : state) {
    EsdfDistanceBatch(view, points.data(), kN, distance.data(),
                      with_gradient ? gradient.data() : nullptr);
    benchmark::DoNotOptimize(distance.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kN);
  state.SetLabel(std::string(local ? "1 m box" : "5 m box") +
                 (with_gradient ? ", distance+gradient" : ", distance"));
}
BENCHMARK(BM_QueryBatch)
    ->ArgNames({"local", "gradient"})
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_QueryBatch)
    ->ArgNames({"local", "gradient"})
    ->Args({1, 1})
    ->Threads(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace automoma::sdf

BENCHMARK_MAIN();
