// bench_collision: sphere-vs-ESDF collision cost + configuration gradient
// for summit_franka (all covering spheres) against FCL distance queries on
// the real collision geometry, for the same configurations in the same run.
//
//   build/bin/bench_collision [--configs N] [--repeat R] [--resolution H] [--robot summit_franka.yaml]
//
// Prints one table row per method (evaluations/s, ns/eval, single thread)
// and the ratio sphere-cost+gradient / FCL distance. The scene is the
// cluttered test scene of tests/collision (12 boxes, cylinders, a ball).

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <string>
#include <thread>

#include "engine/collision/exact_checker.h"
#include "engine/collision/self_collision.h"
#include "engine/collision/sphere_cost.h"
#include "engine/collision/sphere_model.h"
#include "engine/kinematics/robot.h"
#include "engine/sdf/esdf.h"

namespace automoma::collision {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

Eigen::Isometry3d T(double x, double y, double z, double yaw = 0.0) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

// Same scene as tests/collision/collision_test_util.h.
CollisionWorld Scene() {
  CollisionWorld w;
  w.AddBox("counter_north", {2.4, 0.6, 0.9}, T(0.0, 1.9, 0.45));
  w.AddBox("counter_east", {0.6, 1.6, 0.9}, T(1.9, 0.3, 0.45));
  w.AddBox("table_top", {0.9, 0.7, 0.04}, T(-1.2, -0.9, 0.74));
  w.AddCylinder("table_leg", 0.04, 0.72, T(-1.2, -0.9, 0.36));
  w.AddBox("shelf_board_low", {0.8, 0.35, 0.02}, T(1.3, -1.7, 0.5));
  w.AddBox("shelf_board_high", {0.8, 0.35, 0.02}, T(1.3, -1.7, 1.1));
  w.AddBox("shelf_side", {0.02, 0.35, 1.4}, T(0.89, -1.7, 0.7));
  w.AddCylinder("pole_a", 0.05, 2.0, T(0.6, 0.6, 1.0));
  w.AddCylinder("pole_b", 0.08, 1.2, T(-0.7, 0.9, 0.6));
  Eigen::Isometry3d tilted = T(-1.6, 0.6, 1.2, 0.5);
  tilted.rotate(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX()));
  w.AddBox("tilted_cabinet", {0.5, 0.4, 0.6}, tilted);
  w.AddSphere("lamp", 0.15, T(0.2, -0.8, 1.5));
  w.AddBox("wall_cabinet", {1.2, 0.35, 0.7}, T(0.0, 2.0, 1.75));
  return w;
}

Eigen::VectorXd RandomQ(const Model& model, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::VectorXd q(model.num_dofs);
  for (int d = 0; d < model.num_dofs; ++d) {
    double lo = model.lower[d], hi = model.upper[d];
    if (!std::isfinite(lo) || !std::isfinite(hi)) {
      const bool prismatic = model.dof_type[d] == JointType::kPrismatic;
      lo = std::isfinite(lo) ? lo : (prismatic ? -1.4 : -std::numbers::pi);
      hi = std::isfinite(hi) ? hi : (prismatic ? 1.4 : std::numbers::pi);
    }
    if (model.dof_type[d] == JointType::kPrismatic && model.dof_names[d].rfind("base_", 0) == 0) {
      lo = std::max(lo, -1.4);
      hi = std::min(hi, 1.4);
    }
    q[d] = lo + (hi - lo) * u(rng);
  }
  return q;
}

std::string CpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  }
  return "unknown";
}

int Run(int argc, char** argv) {
  int configs = 2000, repeat = 20;
  double resolution = 0.02;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--configs")) configs = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--repeat")) repeat = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--resolution")) resolution = std::atof(argv[i + 1]);
  }
  // The project's robot, found from this source file (CMake compiles it by absolute path).
  std::string robot_file = (std::filesystem::path(__FILE__).parent_path().parent_path() /
                            "configs/robots/summit_franka.yaml")
                               .string();
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--robot")) robot_file = argv[i + 1];
  }
  auto robot = LoadRobotConfig(robot_file);
  if (!robot.ok()) {
    std::fprintf(stderr, "%s\n", std::string(robot.status().message()).c_str());
    return 1;
  }
  const Model& model = robot->model;
  auto spheres = BuildSphereModel(model, &robot->tree, nullptr);
  if (!spheres.ok()) {
    std::fprintf(stderr, "%s\n", std::string(spheres.status().message()).c_str());
    return 1;
  }
  const SelfCollisionModel self = BuildSelfCollisionModel(model, *spheres, nullptr, {});
  const CollisionWorld world = Scene();
  const std::vector<sdf::EsdfShape> shapes = world.ToEsdfShapes();
  const auto t_esdf0 = Clock::now();
  auto esdf = sdf::BuildEsdf(shapes, Eigen::Vector3d(-2.6, -2.6, -0.2),
                             Eigen::Vector3d(2.6, 2.6, 2.3), resolution);
  const auto t_esdf1 = Clock::now();
  if (!esdf.ok()) {
    std::fprintf(stderr, "%s\n", std::string(esdf.status().message()).c_str());
    return 1;
  }
  auto checker = ExactChecker::Create(robot->tree, model, world, &self.mask);
  if (!checker.ok()) {
    std::fprintf(stderr, "%s\n", std::string(checker.status().message()).c_str());
    return 1;
  }
  std::printf("machine: %u hardware threads, %s\n", std::thread::hardware_concurrency(),
              CpuModel().c_str());
  std::printf(
      "robot: summit_franka, %d DoF, %d spheres (covering fit), %d self pairs, %d FCL geometries\n",
      model.num_dofs, spheres->num_spheres, self.num_pairs(), checker->num_robot_geometries());
  std::printf("scene: %d elements; ESDF %dx%dx%d at %.3f m built in %.2f s\n",
              checker->num_world_geometries(), esdf->spec().dims.x(), esdf->spec().dims.y(),
              esdf->spec().dims.z(), resolution, Seconds(t_esdf0, t_esdf1));
  std::printf(
      "configurations: %d (base in [-1.4, 1.4]^2 m, any yaw, arm uniform in limits), single "
      "thread\n\n",
      configs);

  std::mt19937_64 rng(7);
  std::vector<Eigen::VectorXd> qs;
  for (int i = 0; i < configs; ++i) qs.push_back(RandomQ(model, rng));

  const sdf::EsdfView view = esdf->view();
  const SphereCostOptions options{.activation_distance = 0.02, .swept_samples = 4};
  SphereWorkspace ws0(model, *spheres), ws1(model, *spheres);
  Eigen::VectorXd g0(model.num_dofs), g1(model.num_dofs);
  double sink = 0.0;
  auto rate = [&](const char* what, int evals, double s) {
    std::printf("%-44s %10.0f evals/s %10.1f ns/eval\n", what, evals / s, 1e9 * s / evals);
    return evals / s;
  };

  auto t0 = Clock::now();
  for (int r = 0; r < repeat; ++r) {
    for (const Eigen::VectorXd& q : qs)
      sink += SphereEsdfCost(model, *spheres, view, options, q, ws0, g0);
  }
  const double sphere_rate =
      rate("sphere-ESDF cost + gradient (FK incl.)", repeat * configs, Seconds(t0, Clock::now()));

  t0 = Clock::now();
  for (int r = 0; r < repeat; ++r) {
    for (const Eigen::VectorXd& q : qs)
      sink += SphereEsdfCost(model, *spheres, view, options, q, ws0);
  }
  rate("sphere-ESDF cost only (FK incl.)", repeat * configs, Seconds(t0, Clock::now()));

  t0 = Clock::now();
  for (int r = 0; r < repeat; ++r) {
    for (size_t i = 0; i + 1 < qs.size(); ++i) {
      sink +=
          SweptSphereEsdfCost(model, *spheres, view, options, qs[i], qs[i + 1], ws0, ws1, g0, g1);
    }
  }
  rate("swept cost + 2 gradients (k = 4, 2 FK)", repeat * (configs - 1), Seconds(t0, Clock::now()));

  t0 = Clock::now();
  for (int r = 0; r < repeat; ++r) {
    for (const Eigen::VectorXd& q : qs)
      sink += SelfCollisionCost(model, *spheres, self, options, q, ws0, g0);
  }
  rate("self-collision cost + gradient", repeat * configs, Seconds(t0, Clock::now()));

  Data data(model);
  const int fcl_repeat = std::max(1, repeat / 10);
  t0 = Clock::now();
  long narrow = 0;
  for (int r = 0; r < fcl_repeat; ++r) {
    for (const Eigen::VectorXd& q : qs) {
      const DistanceResult d = checker->WorldDistance(q, data);
      sink += d.distance;
      narrow += d.num_narrow_phase;
    }
  }
  const double fcl_rate =
      rate("FCL robot-world min distance", fcl_repeat * configs, Seconds(t0, Clock::now()));
  std::printf("%-44s %10.1f narrow-phase pairs per query (of %d)\n", "",
              double(narrow) / (fcl_repeat * configs),
              checker->num_robot_geometries() * checker->num_world_geometries());

  t0 = Clock::now();
  int collisions = 0;
  for (int r = 0; r < fcl_repeat; ++r) {
    for (const Eigen::VectorXd& q : qs) collisions += checker->CheckWorld(q, data).in_collision;
  }
  rate("FCL robot-world collision (first contact)", fcl_repeat * configs,
       Seconds(t0, Clock::now()));

  std::printf(
      "\nratio sphere cost+gradient / FCL distance: %.1fx  (%.1f%% of configurations in "
      "collision)\n",
      sphere_rate / fcl_rate, 100.0 * collisions / (fcl_repeat * configs));
  std::printf("(checksum %.6g)\n", sink);
  return 0;
}

}  // namespace
}  // namespace automoma::collision

int main(int argc, char** argv) { return automoma::collision::Run(argc, argv); }
