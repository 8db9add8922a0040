// Planning latency and success: summit_franka opens the wall-cabinet
// door (configs/objects/wall_cabinet.yaml, grasp front_center, φ 0 → 1.0 rad
// by default), 11-DoF VKC, the whole PlanTasks pipeline per item: VKC IK at
// φ_0 and φ_T with the sphere collision costs, clustering, trajopt (T = 32,
// dt = 0.15 s) with world/swept/self collision terms, time scaling, strict
// validation (1 mm / 0.01 rad, exact FCL). Free space by default, or the
// kitchen_basic scene (--kitchen: the scene's wall_cabinet element).
//
// Single problem: the same item `--repeats` times with a different
// random_seed each, one thread; latency = wall time of PlanTasks.
// Batch: `--batch` items (seeds 1000 + k) in one PlanTasks call on
// `--threads` threads: wall time, plans/s and success rate.
//
// Run: build/bin/bench_plan [--repeats 20] [--batch 16] [--threads 2] [--goal 1.0] [--kitchen]

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "engine/objects/object_config.h"
#include "engine/scene/scene.h"
#include "engine/tasks/planner.h"

namespace {

using namespace automoma;
using namespace automoma::tasks;
using Clock = std::chrono::steady_clock;

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double k = p * (v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(k)), hi = static_cast<size_t>(std::ceil(k));
  return v[lo] + (k - lo) * (v[hi] - v[lo]);
}

int Fail(const absl::Status& s) {
  std::fprintf(stderr, "error: %s\n", std::string(s.message()).c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 20, batch = 16, threads = 2;
  double goal = 1.0;
  bool kitchen = false;
  for (int i = 1; i < argc; ++i) {
    auto next = [&] {
      return i + 1 < argc ? argv[++i] : (std::fprintf(stderr, "missing value\n"), std::exit(2), "");
    };
    if (!std::strcmp(argv[i], "--repeats"))
      repeats = std::atoi(next());
    else if (!std::strcmp(argv[i], "--batch"))
      batch = std::atoi(next());
    else if (!std::strcmp(argv[i], "--threads"))
      threads = std::atoi(next());
    else if (!std::strcmp(argv[i], "--goal"))
      goal = std::atof(next());
    else if (!std::strcmp(argv[i], "--kitchen"))
      kitchen = true;
    else {
      std::fprintf(
          stderr,
          "usage: bench_plan [--repeats N] [--batch N] [--threads N] [--goal rad] [--kitchen]\n");
      return 2;
    }
  }
  const std::string root = AUTOMOMA_SOURCE_DIR;
  auto robot = LoadRobotConfig(root + "/configs/robots/summit_franka.yaml");
  if (!robot.ok()) return Fail(robot.status());
  auto object = LoadObjectConfig(root + "/configs/objects/wall_cabinet.yaml");
  if (!object.ok()) return Fail(object.status());
  std::optional<SceneDescription> scene;
  VkcTask task;
  task.fixed_link = object->fixed_link;
  task.object_joint_values = object->default_joint_values;
  task.task_joints = object->task_joints;
  for (const Grasp& g : object->grasps) {
    if (g.name == "front_center") task.grasp_link = g.link, task.X_HE = g.X_HG;
  }
  if (kitchen) {
    auto s = LoadScene(root + "/configs/scenes/kitchen_basic.yaml");
    if (!s.ok()) return Fail(s.status());
    scene = *std::move(s);
    task.X_WO = scene->FindElement("wall_cabinet")->X_WE;
  } else {
    task.X_WO.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    task.X_WO.translation() = Eigen::Vector3d(1.1, 0.0, 0.9);
  }
  auto vkc = BuildVkc(MakeVkcRobot(*robot), object->tree, task);
  if (!vkc.ok()) return Fail(vkc.status());
  const Clock::time_point c0 = Clock::now();
  auto ctx = BuildPlanningContext(std::make_shared<const Vkc>(*std::move(vkc)), *robot,
                                  scene ? &*scene : nullptr, kitchen ? "wall_cabinet" : "");
  if (!ctx.ok()) return Fail(ctx.status());
  const double context_s = std::chrono::duration<double>(Clock::now() - c0).count();
  const PlanningContext& c = **ctx;
  const std::string joint = object->task_joints[0];
  PlanItem item;
  item.start_object = *ObjectValuesToVkc(*c.vkc, {{joint, 0.0}});
  item.goal_object = *ObjectValuesToVkc(*c.vkc, {{joint, goal}});

  PlanOptions o;
  o.ik_seeds = 32;
  o.ik_clusters = 2;
  o.trajopt_seeds = 2;
  o.max_pairs = 4;
  o.time_budget_s = 30.0;
  o.validation = validate::ValidationOptions::Strict();
  std::printf(
      "bench_plan: wall_cabinet door 0 -> %.2f rad, %s, %d DoF, %d spheres (%zu world), %d self "
      "pairs, "
      "context %.2f s\n",
      goal, kitchen ? "kitchen_basic" : "free space", c.vkc->num_dofs(), c.spheres->num_spheres,
      c.world_spheres.size(), c.self->num_pairs(), context_s);

  std::vector<double> lat, ik, opt, val;
  int ok = 0;
  for (int k = 0; k < repeats; ++k) {
    o.random_seed = k;
    o.num_threads = 1;
    const Clock::time_point a = Clock::now();
    auto r = PlanTasks(c, {&item, 1}, o);
    const double s = std::chrono::duration<double>(Clock::now() - a).count();
    if (!r.ok()) return Fail(r.status());
    lat.push_back(s);
    ik.push_back((*r)[0].timings.ik_s);
    opt.push_back((*r)[0].timings.trajopt_s);
    val.push_back((*r)[0].timings.validate_s);
    ok += (*r)[0].status == PlanStatus::kSuccess;
    if ((*r)[0].status != PlanStatus::kSuccess) {
      std::printf("  seed %d: %s %s\n", k, std::string(PlanStatusName((*r)[0].status)).c_str(),
                  (*r)[0].message.c_str());
    }
  }
  std::printf(
      "single (1 thread, %d runs): success %d/%d, latency median %.3f s, p95 %.3f s; median ik "
      "%.3f s, "
      "trajopt %.3f s, validate %.3f s\n",
      repeats, ok, repeats, Percentile(lat, 0.5), Percentile(lat, 0.95), Percentile(ik, 0.5),
      Percentile(opt, 0.5), Percentile(val, 0.5));

  if (batch > 0) {
    o.random_seed = 1000;
    o.num_threads = threads;
    const std::vector<PlanItem> items(batch, item);
    const Clock::time_point a = Clock::now();
    auto r = PlanTasks(c, items, o);
    const double s = std::chrono::duration<double>(Clock::now() - a).count();
    if (!r.ok()) return Fail(r.status());
    int good = 0;
    std::vector<double> per;
    for (const PlanResult& p : *r)
      good += p.status == PlanStatus::kSuccess, per.push_back(p.timings.total_s);
    std::printf(
        "batch (%d items, %d threads): %.2f s wall, %.2f plans/s, %.2f valid plans/s, success "
        "%d/%d, "
        "per-item median %.3f s, p95 %.3f s\n",
        batch, threads, s, batch / s, good / s, good, batch, Percentile(per, 0.5),
        Percentile(per, 0.95));
  }
  return 0;
}
