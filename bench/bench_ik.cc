// IK throughput and success, printed as a table (bench/RESULTS.md, "IK").
//
//  1. Franka (shared/assets/franka_panda_curobo/franka_panda.urdf, end link
//     panda_hand, fingers locked): T reachable targets = FK of uniform random
//     configurations (std::mt19937(42)). Ours: SolveIk on all T goals in one
//     call (up to --seeds seeds per goal, stop at the first solution). KDL:
//     orocos ChainIkSolverPos_LMA on the same targets, restarted from uniform
//     random seeds (up to --seeds per target) until a result is within the
//     same tolerance AND the joint limits (LMA ignores limits). Every result
//     of both solvers is verified by KDL forward kinematics. Same process,
//     same run, single thread for KDL; ours at --threads.
//  2. VKC: summit_franka + wall_cabinet door (configs/), grasp front_center,
//     cabinet root at (1.6, 0, 1.3) facing the robot; goals "door at φ with
//     the chain closed" for φ spread over [0, 1.6] rad: goals/s and success.
//     Then the pipeline mode (DESIGN.md §3 steps 1–2): one door state,
//     --pipeline-seeds seeds, every seed run, unique + k-means++ into 20.
//  3. Collision-free IK (engine/tasks/collision_ik.h): the Franka with its
//     cuRobo spheres (franka_curobo_v2.yml) at a cluttered table
//     (tests/ik/cluttered_table.h: table, boxes, bottle, can, shelf board,
//     side wall, pole; ESDF at 2 cm). Targets = hand poses of uniform random
//     configurations that an FCL checker built here (adjacent links +
//     cuRobo's ignore list) finds collision free (std::mt19937(5)): set
//     "anywhere", and set "clutter" with the hand among the objects on the
//     table (x 0.35–0.95 m, |y| ≤ 0.5 m, z 0.22–0.6 m). SolveCollisionFreeIk
//     (default order: plain IK + the exact FCL filter, then sphere world +
//     self costs for goals left without a free solution; also timed with
//     the costs first, and with no costs at all) at --threads,
//     up to --seeds seeds, first free solution; every returned solution is
//     re-checked by the bench's FCL checker and FK. Reference: cuRobo's
//     ~9,000 collision-free IK/s (DESIGN.md, RTX 6000 Ada). Plain SolveIk on
//     the same targets shows how many of its answers collide.
//
// Run: build/bin/bench_ik [--targets 1000] [--threads 2] [--seeds 64]
//      [--mode active|project] [--ow 0.1] [--strict] [--no-kdl] [--no-vkc]
//      [--cfree-targets 500] [--cfree-rows 24] [--no-cfree]

#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "engine/ik/ik.h"
#include "engine/kinematics/model.h"
#include "engine/kinematics/robot.h"
#include "engine/kinematics/urdf_loader.h"
#include "engine/objects/object_config.h"
#include "engine/sdf/esdf.h"
#include "engine/tasks/collision_ik.h"
#include "engine/vkc/chain_constraint.h"
#include "engine/vkc/so3.h"
#include "engine/vkc/vkc.h"
#include "tests/ik/cluttered_table.h"
#include "tests/kinematics/kdl_reference.h"

namespace {

using namespace automoma;
using Clock = std::chrono::steady_clock;

struct Args {
  int targets = 1000;
  int threads = 2;
  int seeds = 64;
  int vkc_goals = 200;
  int pipeline_seeds = 2000;
  bool kdl = true;
  bool vkc = true;
  bool strict = false;
  JointLimitMode mode = JointLimitMode::kActiveSet;
  double ow = 0.1;
  int stall = 5;
  int max_iterations = 100;
  int cfree_targets = 500;
  int cfree_rows = 24;  // IkCollisionModelOptions::ik_collision_rows
};

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// CPU time of the whole process (all threads), s. The machine is shared: wall
// time includes waiting for other processes, CPU time does not.
double ProcessCpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

double LoadAverage() {
  double l = -1.0;
  if (FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf", &l) != 1) l = -1.0;
    std::fclose(f);
  }
  return l;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Eigen::Isometry3d FromKdl(const KDL::Frame& F) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = F.M(r, c);
    X.translation()[r] = F.p[r];
  }
  return X;
}

KDL::Frame ToKdl(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d& R = X.linear();
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0),
                                  R(2, 1), R(2, 2)),
                    KDL::Vector(X.translation().x(), X.translation().y(), X.translation().z()));
}

// Position (m) and rotation (rad) error of a pose against a target.
std::pair<double, double> PoseErrors(const Eigen::Isometry3d& X, const Eigen::Isometry3d& target) {
  return {(X.translation() - target.translation()).norm(),
          so3::Log(target.linear().transpose() * X.linear()).norm()};
}

int RunFranka(const Args& args) {
  const std::string urdf =
      std::string(AUTOMOMA_SHARED_ASSETS_DIR) + "/franka_panda_curobo/franka_panda.urdf";
  UrdfLoadOptions load;
  load.load_visuals = false;  // the asset ships collision meshes only
  auto tree = LoadUrdfFile(urdf, load);
  if (!tree.ok()) {
    std::printf("franka: skipped (%s)\n", std::string(tree.status().message()).c_str());
    return 0;
  }
  CompileOptions copts;
  copts.locked_joints = {{"panda_finger_joint1", 0.04}, {"panda_finger_joint2", 0.04}};
  auto model_or = CompileModel(*tree, copts);
  if (!model_or.ok()) {
    std::printf("franka: %s\n", std::string(model_or.status().message()).c_str());
    return 1;
  }
  const Model& model = *model_or;
  const int ee = model.LinkIndex("panda_hand");
  const int n = model.num_dofs;

  // KDL reference chain base_link → panda_hand, joints mapped by name.
  testing::KdlReference ref;
  std::string error;
  if (!testing::BuildKdlReference(ReadFile(urdf), ref, error)) {
    std::printf("kdl: %s\n", error.c_str());
    return 1;
  }
  KDL::Chain chain;
  ref.tree.getChain(model.link_names[0], "panda_hand", chain);
  std::vector<int> kdl_to_dof;
  for (const KDL::Segment& s : chain.segments) {
    if (s.getJoint().getType() != KDL::Joint::Fixed)
      kdl_to_dof.push_back(model.DofIndex(s.getJoint().getName()));
  }
  if (static_cast<int>(kdl_to_dof.size()) != n) {
    std::printf("kdl chain has %zu joints, model %d\n", kdl_to_dof.size(), n);
    return 1;
  }
  KDL::ChainFkSolverPos_recursive kdl_fk(chain);
  auto kdl_pose = [&](const Eigen::VectorXd& q) {
    KDL::JntArray a(n);
    for (int k = 0; k < n; ++k) a(k) = q[kdl_to_dof[k]];
    KDL::Frame F;
    kdl_fk.JntToCart(a, F);
    return FromKdl(F);
  };

  // Targets.
  std::mt19937 rng(42);
  std::vector<Eigen::Isometry3d> targets(args.targets);
  for (auto& X : targets) {
    Eigen::VectorXd q(n);
    for (int d = 0; d < n; ++d)
      q[d] = std::uniform_real_distribution<double>(model.lower[d], model.upper[d])(rng);
    X = kdl_pose(q);
  }
  const IkTolerance tol = args.strict ? IkTolerance::Strict() : IkTolerance::Default();

  // ---- Ours.
  IkOptions options;
  options.tolerance = tol;
  options.num_seeds = args.seeds;
  options.enough_solutions = 1;
  options.num_threads = args.threads;
  options.limit_mode = args.mode;
  options.orientation_weight = args.ow;
  options.stall_iterations = args.stall;
  options.max_iterations = args.max_iterations;
  std::vector<IkGoal> goals(args.targets);
  for (int t = 0; t < args.targets; ++t)
    goals[t].poses.push_back(PoseTarget{ee, Eigen::Isometry3d::Identity(), targets[t], kFullPose});
  // Warm-up (page in code and data), then the timed run.
  (void)SolveIk(model, std::span(goals).first(std::min(20, args.targets)), options);
  const double c0 = ProcessCpuSeconds();
  const Clock::time_point t0 = Clock::now();
  auto results = SolveIk(model, goals, options);
  const double ours_s = Seconds(Clock::now() - t0);
  const double ours_cpu = ProcessCpuSeconds() - c0;
  if (!results.ok()) {
    std::printf("SolveIk: %s\n", std::string(results.status().message()).c_str());
    return 1;
  }
  int ours_ok = 0, ours_verified = 0, seeds_used = 0;
  long iterations = 0;
  for (int t = 0; t < args.targets; ++t) {
    const IkResult& r = (*results)[t];
    seeds_used += r.seeds_tried;
    if (r.outcome != IkOutcome::kSuccess) continue;
    ++ours_ok;
    const IkSolution& s = r.solutions.front();
    iterations += s.iterations;
    const auto [ep, er] = PoseErrors(kdl_pose(s.q), targets[t]);
    bool in_limits = true;
    for (int d = 0; d < n; ++d) in_limits &= s.q[d] >= model.lower[d] && s.q[d] <= model.upper[d];
    if (ep <= tol.position && er <= tol.rotation && in_limits) ++ours_verified;
  }

  std::printf(
      "\n== Franka IK, %d reachable targets, tolerance %.1f mm / %.3f rad, up to %d seeds/target "
      "==\n",
      args.targets, tol.position * 1e3, tol.rotation, args.seeds);
  std::printf(
      "ours  (%d threads, %s, ow %.2f): %8.0f solves/s wall, %8.0f solves per CPU-second  success "
      "%.1f %% "
      "(KDL-verified %.1f %%)  %.2f seeds/target, %.1f iterations/solution, %.3f s wall, %.3f s "
      "CPU\n",
      args.threads, args.mode == JointLimitMode::kActiveSet ? "active-set" : "project", args.ow,
      args.targets / ours_s, args.targets / ours_cpu, 100.0 * ours_ok / args.targets,
      100.0 * ours_verified / args.targets, static_cast<double>(seeds_used) / args.targets,
      ours_ok ? static_cast<double>(iterations) / ours_ok : 0.0, ours_s, ours_cpu);

  // Single-thread figure as well when running more threads.
  if (args.threads != 1) {
    IkOptions one = options;
    one.num_threads = 1;
    const double c1 = ProcessCpuSeconds();
    const Clock::time_point t1 = Clock::now();
    auto r1 = SolveIk(model, goals, one);
    const double s1 = Seconds(Clock::now() - t1);
    const double cpu1 = ProcessCpuSeconds() - c1;
    int ok1 = 0;
    bool same = true;
    for (int t = 0; t < args.targets; ++t) {
      ok1 += (*r1)[t].outcome == IkOutcome::kSuccess;
      if ((*r1)[t].solutions.size() != (*results)[t].solutions.size() ||
          (!(*r1)[t].solutions.empty() &&
           (*r1)[t].solutions[0].q != (*results)[t].solutions[0].q)) {
        same = false;
      }
    }
    std::printf(
        "ours  (1 thread):                   %8.0f solves/s wall, %8.0f solves per CPU-second  "
        "success %.1f %%  "
        "(identical to %d threads: %s)\n",
        args.targets / s1, args.targets / cpu1, 100.0 * ok1 / args.targets, args.threads,
        same ? "yes" : "NO");
  }

  if (args.kdl) {
    Eigen::Matrix<double, 6, 1> L;
    L << 1, 1, 1, args.ow, args.ow, args.ow;
    // Stop at the same accuracy our seeds stop at (tolerance × 0.1, weighted like ours).
    const double eps = 0.1 * std::hypot(tol.position, args.ow * tol.rotation);
    KDL::ChainIkSolverPos_LMA lma(chain, L, eps, args.max_iterations);
    std::mt19937 srng(7);
    int kdl_ok = 0, kdl_out_of_limits = 0;
    long kdl_seeds = 0;
    KDL::JntArray q_init(n), q_out(n);
    const double c2 = ProcessCpuSeconds();
    const Clock::time_point t2 = Clock::now();
    for (int t = 0; t < args.targets; ++t) {
      const KDL::Frame goal = ToKdl(targets[t]);
      for (int s = 0; s < args.seeds; ++s) {
        ++kdl_seeds;
        for (int k = 0; k < n; ++k) {
          const int d = kdl_to_dof[k];
          q_init(k) = std::uniform_real_distribution<double>(model.lower[d], model.upper[d])(srng);
        }
        lma.CartToJnt(q_init, goal, q_out);
        Eigen::VectorXd q(n);
        bool in_limits = true;
        for (int k = 0; k < n; ++k) {
          const int d = kdl_to_dof[k];
          q[d] = q_out(k);
          in_limits &= q[d] >= model.lower[d] && q[d] <= model.upper[d];
        }
        const auto [ep, er] = PoseErrors(kdl_pose(q), targets[t]);
        if (ep <= tol.position && er <= tol.rotation) {
          if (in_limits) {
            ++kdl_ok;
            break;
          }
          ++kdl_out_of_limits;
        }
      }
    }
    const double kdl_s = Seconds(Clock::now() - t2);
    const double kdl_cpu = ProcessCpuSeconds() - c2;
    std::printf(
        "KDL LMA (1 thread, restarts):       %8.0f solves/s wall, %8.0f solves per CPU-second  "
        "success %.1f %%  "
        "%.2f seeds/target (%d converged outside the limits), %.3f s wall, %.3f s CPU\n",
        args.targets / kdl_s, args.targets / kdl_cpu, 100.0 * kdl_ok / args.targets,
        static_cast<double>(kdl_seeds) / args.targets, kdl_out_of_limits, kdl_s, kdl_cpu);
    std::printf("ratio ours(%d threads)/KDL(1 thread), wall: %.1fx; per CPU-second: %.1fx\n",
                args.threads, kdl_s / ours_s, kdl_cpu / ours_cpu);
    std::printf(
        "cuRobo reference (GPU, RTX 6000 Ada): ~42,000 solves/s; ours %d threads wall: %.2fx of "
        "it; "
        "CPU-time bound for %u idle cores: %.0f solves/s = %.2fx\n",
        args.threads, args.targets / ours_s / 42000.0, std::thread::hardware_concurrency(),
        std::thread::hardware_concurrency() * args.targets / ours_cpu,
        std::thread::hardware_concurrency() * args.targets / ours_cpu / 42000.0);
  }
  return 0;
}

int RunVkc(const Args& args) {
  const std::string root = AUTOMOMA_SOURCE_DIR;
  auto robot = LoadRobotConfig(root + "/configs/robots/summit_franka.yaml");
  auto object = LoadObjectConfig(root + "/configs/objects/wall_cabinet.yaml");
  if (!robot.ok() || !object.ok()) {
    std::printf("vkc: skipped (%s %s)\n", std::string(robot.status().message()).c_str(),
                std::string(object.status().message()).c_str());
    return 0;
  }
  VkcTask task;
  task.X_WO = Eigen::Isometry3d::Identity();
  task.X_WO.translation() = Eigen::Vector3d(1.6, 0.0, 1.3);
  task.X_WO.linear() =
      Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  task.object_joint_values = object->default_joint_values;
  task.grasp_link = object->grasps[0].link;
  task.X_HE = object->grasps[0].X_HG;
  task.task_joints = object->task_joints;
  auto vkc = BuildVkc(MakeVkcRobot(*robot), object->tree, task);
  if (!vkc.ok()) {
    std::printf("BuildVkc: %s\n", std::string(vkc.status().message()).c_str());
    return 1;
  }
  IkOptions options;
  options.num_seeds = args.seeds;
  options.enough_solutions = 1;
  options.num_threads = args.threads;
  options.limit_mode = args.mode;
  options.orientation_weight = args.ow;
  options.stall_iterations = args.stall;
  options.max_iterations = args.max_iterations;
  options.joint_weights = *RobotVectorToVkc(*vkc, robot->model, robot->joint_weights, 1.0);
  std::vector<IkGoal> goals;
  for (int i = 0; i < args.vkc_goals; ++i) {
    const double phi = 1.6 * i / std::max(1, args.vkc_goals - 1);
    goals.push_back(*MakeVkcGoal(*vkc, std::map<std::string, double>{{"door_joint", phi}}));
  }
  const double c0 = ProcessCpuSeconds();
  const Clock::time_point t0 = Clock::now();
  auto results = SolveVkcIk(*vkc, goals, options);
  const double dt = Seconds(Clock::now() - t0);
  const double cpu = ProcessCpuSeconds() - c0;
  int ok = 0, verified = 0, seeds = 0;
  long iterations = 0;
  ChainWorkspace cws(*vkc);
  Eigen::VectorXd h(vkc->num_residuals());
  for (size_t g = 0; g < goals.size(); ++g) {
    const IkResult& r = (*results)[g];
    seeds += r.seeds_tried;
    if (r.outcome != IkOutcome::kSuccess) continue;
    ++ok;
    iterations += r.solutions[0].iterations;
    ChainResidual(*vkc, cws, r.solutions[0].q, h);
    if (h.head<3>().norm() <= options.tolerance.position &&
        h.tail<3>().norm() <= options.tolerance.rotation)
      ++verified;
  }
  std::printf(
      "\n== VKC IK, summit_franka + wall_cabinet door (%d DoF), %d door angles in [0, 1.6] rad "
      "==\n",
      vkc->num_dofs(), args.vkc_goals);
  std::printf(
      "ours  (%d threads): %8.0f solves/s wall, %8.0f solves per CPU-second  success %.1f %% "
      "(chain re-checked "
      "%.1f %%)  %.2f seeds/goal, %.1f iterations/solution, %.3f s wall, %.3f s CPU\n",
      args.threads, goals.size() / dt, goals.size() / cpu, 100.0 * ok / goals.size(),
      100.0 * verified / goals.size(), static_cast<double>(seeds) / goals.size(),
      ok ? static_cast<double>(iterations) / ok : 0.0, dt, cpu);

  // Pipeline mode: one state, many seeds, every seed run, unique + clustered.
  IkOptions pipe = options;
  pipe.num_seeds = args.pipeline_seeds;
  pipe.enough_solutions = 0;
  pipe.max_clusters = 20;
  pipe.seeds_per_wave = 32;
  const std::vector<IkGoal> one = {
      *MakeVkcGoal(*vkc, std::map<std::string, double>{{"door_joint", 0.8}})};
  const double c1 = ProcessCpuSeconds();
  const Clock::time_point t1 = Clock::now();
  auto pr = SolveVkcIk(*vkc, one, pipe);
  const double pt = Seconds(Clock::now() - t1);
  const double pcpu = ProcessCpuSeconds() - c1;
  const IkResult& r = (*pr)[0];
  std::printf(
      "pipeline (door 0.8 rad, %d seeds, %d threads): %.3f s wall (%.0f seeds/s), %.3f s CPU; %d "
      "converged, "
      "%d unique, %zu clusters\n",
      args.pipeline_seeds, args.threads, pt, args.pipeline_seeds / pt, pcpu, r.num_converged,
      r.num_unique, r.solutions.size());
  return 0;
}

}  // namespace

int RunCollisionFree(const Args& args) {
  const std::string assets = AUTOMOMA_SHARED_ASSETS_DIR;
  auto robot_or = testing::AssembleFranka(assets);
  if (!robot_or.ok()) {
    std::printf("collision-free IK: skipped (%s)\n",
                std::string(robot_or.status().message()).c_str());
    return 0;
  }
  const RobotDescription& robot = *robot_or;
  const Model& model = robot.model;
  const collision::CollisionWorld world = testing::ClutteredTable();
  const Clock::time_point t0 = Clock::now();
  auto esdf = sdf::BuildEsdf(world.ToEsdfShapes(), testing::ClutteredTableMin(),
                             testing::ClutteredTableMax(), 0.02);
  auto spheres =
      collision::ReadCuroboSphereConfig(assets + "/franka_panda_curobo/franka_curobo_v2.yml");
  if (!esdf.ok() || !spheres.ok()) {
    std::printf("collision-free IK: setup failed\n");
    return 1;
  }
  tasks::IkCollisionModelOptions cmo;
  cmo.ik_collision_rows = args.cfree_rows;
  auto cm = tasks::BuildIkCollisionModel(robot.tree, model, &*spheres, &world,
                                         std::make_shared<const sdf::Esdf>(*std::move(esdf)), cmo);
  if (!cm.ok()) {
    std::printf("collision-free IK: %s\n", std::string(cm.status().message()).c_str());
    return 1;
  }
  const double setup_s = Seconds(Clock::now() - t0);
  // The bench's own FCL checker.
  collision::LinkPairMask mask = collision::AdjacentLinkMask(model);
  collision::IgnoreNamedPairs(model, spheres->self_collision_ignore,
                              collision::IgnoreReason::kConfig, mask);
  auto reference = collision::ExactChecker::Create(robot.tree, model, world, &mask);
  if (!reference.ok()) return 1;
  Data data(model);

  std::printf(
      "\n== Collision-free IK, Franka (cuRobo spheres: %d, self pairs %d) at a cluttered table "
      "(%zu "
      "obstacles), up to %d seeds/target, %d threads, %d rows per cost; setup %.2f s ==\n",
      cm->spheres->num_spheres, cm->self->num_pairs(), world.elements.size(), args.seeds,
      args.threads, args.cfree_rows, setup_s);
  for (const bool clutter : {false, true}) {
    std::mt19937 rng(5);
    std::vector<Eigen::Isometry3d> targets;
    long drawn = 0;
    while (static_cast<int>(targets.size()) < args.cfree_targets && drawn < 50000000) {
      ++drawn;
      Eigen::VectorXd q(model.num_dofs);
      for (int d = 0; d < q.size(); ++d) {
        q[d] = std::uniform_real_distribution<double>(model.lower[d], model.upper[d])(rng);
      }
      ForwardKinematics(model, data, q);
      const Eigen::Vector3d p = data.X_WL[robot.end_effector].translation();
      if (clutter &&
          (p.x() < 0.35 || p.x() > 0.95 || std::abs(p.y()) > 0.5 || p.z() < 0.22 || p.z() > 0.6))
        continue;
      if (reference->Check(q, data).in_collision) continue;
      targets.push_back(data.X_WL[robot.end_effector]);
    }
    std::vector<IkGoal> goals(targets.size());
    for (size_t g = 0; g < targets.size(); ++g) {
      goals[g].poses.push_back(
          {robot.end_effector, Eigen::Isometry3d::Identity(), targets[g], kFullPose});
    }
    IkOptions options;
    options.num_seeds = args.seeds;
    options.num_threads = args.threads;
    options.joint_weights = robot.joint_weights;
    options.random_seed = 1;
    const double c0 = ProcessCpuSeconds();
    const Clock::time_point w0 = Clock::now();
    auto results = tasks::SolveCollisionFreeIk(model, nullptr, *cm, goals, options);
    const double wall = Seconds(Clock::now() - w0);
    const double cpu = ProcessCpuSeconds() - c0;
    if (!results.ok()) return 1;
    int ok = 0, verified = 0, all_collide = 0;
    long iterations = 0, seeds_tried = 0;
    for (size_t g = 0; g < goals.size(); ++g) {
      const IkResult& r = (*results)[g];
      seeds_tried += r.seeds_tried;
      if (r.outcome != IkOutcome::kSuccess) {
        all_collide += r.message.find("collide") != std::string::npos;
        continue;
      }
      ++ok;
      iterations += r.solutions.front().iterations;
      const Eigen::VectorXd& q = r.solutions.front().q;
      ForwardKinematics(model, data, q);
      const auto [ep, er] = PoseErrors(data.X_WL[robot.end_effector], targets[g]);
      const collision::CheckResult check = reference->Check(q, data);
      if (ep <= options.tolerance.position && er <= options.tolerance.rotation &&
          !check.in_collision) {
        ++verified;
      } else if (ok - verified <= 3) {  // the first few, for diagnosis
        std::printf("         not verified: target %zu, errors %.2g m %.2g rad, %s\n", g, ep, er,
                    check.in_collision ? (check.pair.link_a_name + " vs " + check.pair.name_b +
                                          " depth " + std::to_string(check.penetration_depth))
                                             .c_str()
                                       : "no contact");
      }
    }
    // The exact filter alone (no sphere costs): the cost terms' share.
    tasks::IkCollisionModel filter_only = *cm;
    filter_only.costs.clear();
    const Clock::time_point f0 = Clock::now();
    auto filtered = tasks::SolveCollisionFreeIk(model, nullptr, filter_only, goals, options);
    const double filter_wall = Seconds(Clock::now() - f0);
    int filter_ok = 0;
    long filter_iterations = 0, filter_seeds = 0;
    for (const IkResult& r : *filtered) {
      filter_seeds += r.seeds_tried;
      if (r.outcome != IkOutcome::kSuccess) continue;
      ++filter_ok;
      filter_iterations += r.solutions.front().iterations;
    }
    // The other round order (sphere costs in the first round).
    const Clock::time_point k0 = Clock::now();
    auto costs_first = tasks::SolveCollisionFreeIk(model, nullptr, *cm, goals, options, {},
                                                   {.order = tasks::CollisionIkOrder::kCostsFirst});
    const double costs_first_wall = Seconds(Clock::now() - k0);
    int costs_first_ok = 0;
    for (const IkResult& r : *costs_first) costs_first_ok += r.outcome == IkOutcome::kSuccess;
    // Plain IK on the same targets: how often its first answer collides.
    IkOptions plain = options;
    auto unchecked = SolveIk(model, goals, plain);
    int plain_ok = 0, plain_colliding = 0;
    for (const IkResult& r : *unchecked) {
      if (r.outcome != IkOutcome::kSuccess) continue;
      ++plain_ok;
      plain_colliding += reference->Check(r.solutions.front().q, data).in_collision;
    }
    const double n = static_cast<double>(goals.size());
    std::printf(
        "%-8s %4zu targets (%ld draws): %7.0f collision-free IK/s wall, %7.0f per CPU-second  "
        "success %.1f %% "
        "(FCL+FK-verified %.1f %%, %d ended 'all solutions collide')  %.3f s wall, %.3f s CPU\n",
        clutter ? "clutter" : "anywhere", goals.size(), drawn, n / wall, n / cpu, 100.0 * ok / n,
        100.0 * verified / n, all_collide, wall, cpu);
    std::printf(
        "         plain SolveIk on the same targets: %d solved, first answer collides in %d (%.1f "
        "%%)\n",
        plain_ok, plain_colliding, plain_ok ? 100.0 * plain_colliding / plain_ok : 0.0);
    std::printf(
        "         default order: %.2f seeds/target (accepted waves), %.1f iterations/solution\n",
        seeds_tried / n, ok ? static_cast<double>(iterations) / ok : 0.0);
    std::printf(
        "         FCL filter only (no sphere costs): %7.0f collision-free IK/s wall, success %.1f "
        "%%, %.2f "
        "seeds/target, %.1f iterations/solution\n",
        n / filter_wall, 100.0 * filter_ok / n, filter_seeds / n,
        filter_ok ? static_cast<double>(filter_iterations) / filter_ok : 0.0);
    std::printf(
        "         costs first (CollisionIkOrder::kCostsFirst): %7.0f collision-free IK/s wall, "
        "success %.1f %%; "
        "default filter-first is %.2fx faster\n",
        n / costs_first_wall, 100.0 * costs_first_ok / n, costs_first_wall / wall);
    std::printf(
        "         vs cuRobo ~9,000 collision-free IK/s (GPU, RTX 6000 Ada): ours %d threads wall "
        "%.3fx; "
        "CPU-time bound for %u cores: %.0f/s = %.3fx\n",
        args.threads, n / wall / 9000.0, std::thread::hardware_concurrency(),
        std::thread::hardware_concurrency() * n / cpu,
        std::thread::hardware_concurrency() * n / cpu / 9000.0);
  }
  return 0;
}

int main(int argc, char** argv) {
  Args args;
  for (int i = 1; i < argc; ++i) {
    auto next = [&]() -> const char* { return i + 1 < argc ? argv[++i] : ""; };
    if (!std::strcmp(argv[i], "--targets"))
      args.targets = std::atoi(next());
    else if (!std::strcmp(argv[i], "--threads"))
      args.threads = std::atoi(next());
    else if (!std::strcmp(argv[i], "--seeds"))
      args.seeds = std::atoi(next());
    else if (!std::strcmp(argv[i], "--vkc-goals"))
      args.vkc_goals = std::atoi(next());
    else if (!std::strcmp(argv[i], "--pipeline-seeds"))
      args.pipeline_seeds = std::atoi(next());
    else if (!std::strcmp(argv[i], "--no-kdl"))
      args.kdl = false;
    else if (!std::strcmp(argv[i], "--no-vkc"))
      args.vkc = false;
    else if (!std::strcmp(argv[i], "--cfree-targets"))
      args.cfree_targets = std::atoi(next());
    else if (!std::strcmp(argv[i], "--no-cfree"))
      args.cfree_targets = 0;
    else if (!std::strcmp(argv[i], "--cfree-rows"))
      args.cfree_rows = std::atoi(next());
    else if (!std::strcmp(argv[i], "--no-franka"))
      args.targets = 0;
    else if (!std::strcmp(argv[i], "--strict"))
      args.strict = true;
    else if (!std::strcmp(argv[i], "--ow"))
      args.ow = std::atof(next());
    else if (!std::strcmp(argv[i], "--stall"))
      args.stall = std::atoi(next());
    else if (!std::strcmp(argv[i], "--max-iterations"))
      args.max_iterations = std::atoi(next());
    else if (!std::strcmp(argv[i], "--mode")) {
      args.mode = std::strcmp(next(), "project") == 0 ? JointLimitMode::kProject
                                                      : JointLimitMode::kActiveSet;
    } else {
      std::printf("unknown argument %s\n", argv[i]);
      return 2;
    }
  }
  std::printf("machine: %u hardware threads, load average %.2f at start\n",
              std::thread::hardware_concurrency(), LoadAverage());
  int rc = 0;
  if (args.targets > 0) rc |= RunFranka(args);
  if (args.vkc) rc |= RunVkc(args);
  if (args.cfree_targets > 0) rc |= RunCollisionFree(args);
  std::printf("load average %.2f at end\n", LoadAverage());
  return rc;
}
