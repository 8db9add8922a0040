// Franka planning benchmark with a classical peer:
// our trajectory optimizer vs OMPL RRTConnect + path simplification, both
// collision-checked against the same scene, on the SAME start/goal pairs,
// both validated by the SAME independent check.
//
// Robot: the 7-DoF Franka of the shared cuRobo assets
// (franka_panda_curobo/franka_panda.urdf, fingers locked at 0.04 m, fixed
// base at the world origin), cuRobo v2 collision spheres
// (franka_curobo_v2.yml). Skips with a message when the asset is absent.
//
// Scene (built in code as a collision::CollisionWorld; the ESDF is built
// from the same shapes at --esdf-res): a floor, a pedestal under the robot,
// a table in front of it (x 0.35..1.05 m, top at z = 0.2 m) with boxes and
// cylinders on it, a shelf board above it, a side wall, a pole and a crate
// around it (bench/franka_planning.h, shared with bench_motion).
//
// Problems: configurations drawn uniformly within the joint limits, kept
// when ExactChecker (FCL on the URDF collision meshes: world + self) finds
// them free; a (start, goal) pair is kept when the straight joint-space
// segment between them collides (ExactChecker::CheckMotion), so no problem
// is trivial. Fixed seed (bench::MakeFreeSegmentProblems).
//
// Our planner ("trajopt"): one Vkc of the robot alone — BuildVkc with an
// empty base, the 7 arm joints and a one-link "payload" object without
// geometry riding rigidly on panda_hand (ChainConstraint::kFree, no object
// DoFs, 0 chain rows) —, OptimizeTrajectories with a kConfiguration goal,
// T = 32, dt = 0.15 s, banded LM, time scaling on, the collision terms of
// engine/tasks/collision_terms.h (world ESDF spheres + swept spheres + self
// spheres), seeds = linear interpolation + sine-bump perturbations
// (num_seeds = --seeds, σ = --sigma, first success stops). Around the
// optimizer, in this file only: (1) a precheck — a start or goal that
// penetrates the sphere model cannot meet trajopt's success test and is
// answered as a failure at once (--precheck 0 turns it off); (2) one retry
// for every problem whose optimisation failed or (--validate-retry, on by
// default) whose result the validation below rejects: --retry-seeds seeds,
// σ = --retry-sigma, warm-started from the line plus one random sine bump
// (the linear seed itself already failed).
//
// Peer ("ompl"): og::SimpleSetup on a RealVectorStateSpace with the joint
// limits, RRTConnect (default range), ExactChecker::Check as the state
// validity checker and, by default (--ompl-motion exact), a MotionValidator
// that is ExactChecker::CheckMotion at the validation resolution, so the
// planner checks edges exactly as the validation does; --ompl-motion
// discrete uses OMPL's DiscreteMotionValidator at --ompl-resolution (a
// fraction of the space extent) instead. solve(--ompl-time) then
// simplifySolution() (shortcutting, vertex reduction, smoothing, to its own
// fixed point).
//
// Validation (both, the same function): the path starts at the start and
// ends at the goal (1e-6), every waypoint lies within the joint limits,
// and ExactChecker::CheckMotion (resolution --val-res m of robot-point
// travel, world + self) finds every segment between consecutive waypoints
// free. Only valid paths count as successes. For trajopt the checked path
// is the optimizer's T waypoints (what the time-scaled spline interpolates).
//
// Latency = wall time of one planner call (trajopt: precheck, optimisation,
// the in-loop validation that decides the retry, and the retry; ompl:
// solve + simplify), the final validation excluded; single problems on
// one thread, then a batch of --batch problems on --threads threads
// (trajopt: one OptimizeTrajectories call, plus one call for the retries;
// ompl: one SimpleSetup per thread taking problems from a shared counter).
//
// Run: build/bin/bench_plan_franka [--problems 100] [--batch 32] [--threads 2]
//        [--seeds 4] [--sigma 0.5] [--retry-seeds 16] [--retry-sigma 1.0] [--iters 100]
//        [--precheck 1] [--validate-retry 1] [--sphere-buffer 0 (m)]
//        [--ompl-time 1.0] [--ompl-motion exact|discrete] [--ompl-resolution 0.005]
//        [--val-res 0.01] [--esdf-res 0.02] [--seed 1] [--verbose 0]
// Results and reading: bench/RESULTS.md "Franka planning vs OMPL".

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/collision/exact_checker.h"
#include "engine/collision/self_collision.h"
#include "engine/collision/sphere_model.h"
#include "engine/kinematics/model.h"
#include "engine/kinematics/robot.h"
#include "engine/sdf/esdf.h"
#include "engine/tasks/collision_terms.h"
#include "engine/trajopt/trajopt.h"
#include "engine/vkc/vkc.h"

#include "bench/franka_planning.h"

#if AUTOMOMA_HAVE_OMPL
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#endif

namespace {

using namespace automoma;
using Clock = std::chrono::steady_clock;

struct Args {
  int problems = 100;
  int batch = 32;
  int threads = 2;
  int seeds = 4;
  int retry_seeds = 16;
  double sigma = 0.5;
  double retry_sigma = 1.0;
  int iters = 100;
  bool precheck = true;
  double sphere_buffer = 0.0;
  bool validate_retry = true;
  double ompl_time = 1.0;
  std::string ompl_motion = "exact";
  double ompl_resolution = 0.005;
  double val_res = 0.01;
  double esdf_res = 0.02;
  unsigned seed = 1;
  bool verbose = false;
};
using trajopt::TrajoptOutcomeName;

Args ParseArgs(int argc, char** argv) {
  Args a;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    const char* v = argv[i + 1];
    if (k == "--problems")
      a.problems = std::atoi(v);
    else if (k == "--batch")
      a.batch = std::atoi(v);
    else if (k == "--threads")
      a.threads = std::atoi(v);
    else if (k == "--seeds")
      a.seeds = std::atoi(v);
    else if (k == "--retry-seeds")
      a.retry_seeds = std::atoi(v);
    else if (k == "--sigma")
      a.sigma = std::atof(v);
    else if (k == "--retry-sigma")
      a.retry_sigma = std::atof(v);
    else if (k == "--iters")
      a.iters = std::atoi(v);
    else if (k == "--precheck")
      a.precheck = std::atoi(v) != 0;
    else if (k == "--sphere-buffer")
      a.sphere_buffer = std::atof(v);
    else if (k == "--validate-retry")
      a.validate_retry = std::atoi(v) != 0;
    else if (k == "--ompl-time")
      a.ompl_time = std::atof(v);
    else if (k == "--ompl-motion")
      a.ompl_motion = v;
    else if (k == "--ompl-resolution")
      a.ompl_resolution = std::atof(v);
    else if (k == "--val-res")
      a.val_res = std::atof(v);
    else if (k == "--esdf-res")
      a.esdf_res = std::atof(v);
    else if (k == "--seed")
      a.seed = static_cast<unsigned>(std::atoi(v));
    else if (k == "--verbose")
      a.verbose = std::atoi(v) != 0;
    else
      std::fprintf(stderr, "unknown option %s\n", k.c_str());
  }
  return a;
}

using bench::Percentile;

// Everything both planners share.
struct Setup {
  RobotDescription robot;
  std::shared_ptr<const Vkc> vkc;
  collision::CollisionWorld world;
  std::shared_ptr<const sdf::Esdf> esdf;
  std::shared_ptr<const collision::SphereModel> spheres;
  std::shared_ptr<const collision::SelfCollisionModel> self;
  std::vector<int> world_spheres;
  std::unique_ptr<collision::ExactChecker> checker;
  std::vector<std::shared_ptr<const trajopt::ResidualTerm>> terms;
};

template <typename T>
T OrDie(absl::StatusOr<T> v, const char* what) {
  if (!v.ok()) {
    std::fprintf(stderr, "%s: %s\n", what, std::string(v.status().message()).c_str());
    std::exit(1);
  }
  return *std::move(v);
}

Setup MakeSetup(const std::string& assets, const Args& args) {
  Setup s;
  RobotConfig cfg;
  cfg.source = "bench_plan_franka";
  cfg.urdf = assets + "/franka_panda_curobo/franka_panda.urdf";
  cfg.urdf_options.load_visuals = false;
  cfg.end_effector_link = "panda_hand";
  cfg.curobo_yaml = assets + "/franka_panda_curobo/franka_curobo_v2.yml";
  cfg.curobo_lock_joints = true;  // panda_finger_joint1/2 at 0.04 m
  s.robot = OrDie(AssembleRobot(cfg), "AssembleRobot");

  // The robot alone as a VKC: no base DoFs, a geometry-free payload link on
  // the hand, nothing held by the chain.
  const VkcRobot vr = MakeVkcRobot(s.robot);
  KinematicTree payload;
  payload.name = "payload";
  payload.root_link = "payload";
  payload.links.push_back(LinkDescription{"payload", {}, {}, std::nullopt});
  VkcTask task;
  task.grasp_link = "payload";
  task.constraint = ChainConstraint::kFree;
  VkcOptions vo;
  vo.object_prefix = "payload_";
  s.vkc = std::make_shared<const Vkc>(OrDie(BuildVkc(vr, payload, task, vo), "BuildVkc"));

  s.world = bench::FrankaTableScene();
  const std::vector<sdf::EsdfShape> shapes = s.world.ToEsdfShapes();
  s.esdf = std::make_shared<const sdf::Esdf>(
      OrDie(sdf::BuildEsdf(shapes, Eigen::Vector3d(-1.1, -1.1, -0.5),
                           Eigen::Vector3d(1.3, 1.1, 1.3), args.esdf_res),
            "BuildEsdf"));

  collision::SphereConfig sc =
      OrDie(collision::ReadCuroboSphereConfig(cfg.curobo_yaml), "sphere config");
  sc.collision_sphere_buffer +=
      args.sphere_buffer;  // cuRobo's collision_sphere_buffer (0 in the file)
  collision::SphereModelOptions so;
  so.skip_unknown_config_links = true;  // attached_object
  s.spheres = std::make_shared<const collision::SphereModel>(
      OrDie(collision::BuildSphereModel(s.vkc->model, &s.vkc->tree, &sc, so), "BuildSphereModel"));
  collision::SelfCollisionOptions self_o;
  self_o.always_colliding.num_samples = 300;
  s.self = std::make_shared<const collision::SelfCollisionModel>(
      collision::BuildSelfCollisionModel(s.vkc->model, *s.spheres, &sc, {}, self_o));
  s.world_spheres = tasks::WorldSphereIndices(*s.vkc, *s.spheres);
  s.checker = std::make_unique<collision::ExactChecker>(
      OrDie(collision::ExactChecker::Create(s.vkc->tree, s.vkc->model, s.world, &s.self->mask),
            "ExactChecker"));

  tasks::CollisionTermOptions co;
  s.terms.push_back(
      std::make_shared<tasks::WorldCollisionTerm>(s.spheres, s.esdf, s.world_spheres, co));
  s.terms.push_back(
      std::make_shared<tasks::SweptCollisionTerm>(s.spheres, s.esdf, s.world_spheres, co));
  s.terms.push_back(std::make_shared<tasks::SelfCollisionTerm>(s.spheres, s.self, co));
  return s;
}

using Problem = bench::JointProblem;

std::vector<Problem> MakeProblems(const Setup& s, int count, unsigned seed,
                                  const collision::MotionCheckOptions& mo, int* samples_drawn) {
  return bench::MakeFreeSegmentProblems(*s.checker, count, seed, mo, samples_drawn);
}

// The independent check of the header comment. path: n × K.
bool ValidPath(const Setup& s, const Problem& p, const Eigen::MatrixXd& path,
               const collision::MotionCheckOptions& mo, Data& data, std::string* why = nullptr) {
  const Model& m = s.vkc->model;
  if (path.rows() != m.num_dofs || path.cols() < 2) return false;
  if ((path.col(0) - p.start).cwiseAbs().maxCoeff() > 1e-6) return false;
  if ((path.col(path.cols() - 1) - p.goal).cwiseAbs().maxCoeff() > 1e-6) return false;
  for (int k = 0; k < path.cols(); ++k) {
    for (int d = 0; d < m.num_dofs; ++d) {
      if (!(path(d, k) >= m.lower[d] && path(d, k) <= m.upper[d])) return false;
    }
  }
  for (int k = 0; k + 1 < path.cols(); ++k) {
    const collision::MotionCheckResult r =
        s.checker->CheckMotion(path.col(k), path.col(k + 1), data, mo);
    if (r.in_collision || r.step_limited) {
      if (why != nullptr) {
        *why = r.step_limited
                   ? "step limited"
                   : "segment " + std::to_string(k) + " tau " + std::to_string(r.tau) + ": " +
                         r.contact.pair.link_a_name + " vs " + r.contact.pair.name_b + " depth " +
                         std::to_string(r.contact.penetration_depth);
      }
      return false;
    }
  }
  return true;
}

// Worst sphere-model penetration at q (m): world spheres vs the ESDF and
// self pairs; > 0 means trajopt's success test cannot pass at that waypoint.
double SpherePenetration(const Setup& s, const Eigen::VectorXd& q) {
  collision::SphereWorkspace ws(s.vkc->model, *s.spheres);
  collision::UpdateSpheres(s.vkc->model, *s.spheres, q, ws);
  double worst = -1.0;
  const double* c = ws.centers_W.data();
  for (const int i : s.world_spheres) {
    worst = std::max(worst, s.spheres->radius[i] - s.esdf->Distance(Eigen::Vector3d(
                                                       c[3 * i], c[3 * i + 1], c[3 * i + 2])));
  }
  for (int k = 0; k < s.self->num_pairs(); ++k) {
    const int i = s.self->pair_a[k], j = s.self->pair_b[k];
    const double d = (Eigen::Vector3d(c[3 * i], c[3 * i + 1], c[3 * i + 2]) -
                      Eigen::Vector3d(c[3 * j], c[3 * j + 1], c[3 * j + 2]))
                         .norm();
    worst =
        std::max(worst, s.spheres->radius[i] + s.spheres->radius[j] + s.self->pair_buffer[k] - d);
  }
  return worst;
}

struct Outcome {
  double ms = 0.0;
  bool planner_ok = false;  // the planner reported a solution
  bool valid = false;       // ... that passed ValidPath
  bool retried = false;
  int waypoints = 0;
  Eigen::MatrixXd path;
  Eigen::MatrixXd samples;  // trajopt: the time-scaled spline resampled (n × K)
};

struct Stats {
  std::vector<double> ms, ms_valid;
  int planner_ok = 0, valid = 0, retried = 0, runs = 0;
  int feasible_runs = 0,
      feasible_valid = 0;  // problems whose start and goal clear the sphere model
  void Add(const Outcome& o, bool sphere_feasible) {
    feasible_runs += sphere_feasible;
    feasible_valid += sphere_feasible && o.valid;
    ++runs;
    ms.push_back(o.ms);
    planner_ok += o.planner_ok;
    valid += o.valid;
    retried += o.retried;
    if (o.valid) ms_valid.push_back(o.ms);
  }
};

// ---- Our planner.
trajopt::TrajoptOptions TrajoptBase(const Setup& s) {
  trajopt::TrajoptOptions o;
  trajopt::SetDofVectors(OrDie(MakeVkcDofVectors(*s.vkc, s.robot), "MakeVkcDofVectors"), o);
  o.terms = s.terms;
  o.num_threads = 1;
  return o;
}

// Plans problems[i] for i in `which` (one call), then retries the failures.
std::vector<Outcome> PlanTrajopt(const Setup& s, const std::vector<Problem>& problems,
                                 const std::vector<int>& which, const Args& args, int threads,
                                 uint64_t random_seed, const collision::MotionCheckOptions& mo) {
  trajopt::TrajoptOptions o = TrajoptBase(s);
  o.num_threads = threads;
  o.num_seeds = args.seeds;
  o.seed_perturbation = args.sigma;
  o.lm.max_iterations = args.iters;
  o.random_seed = random_seed;
  const auto t0 = Clock::now();
  // Precheck (like OMPL's and cuRobo's invalid-start answers): a start or
  // goal that penetrates the sphere model cannot meet trajopt's success
  // conditions, so it is answered at once as a failure.
  std::vector<int> posed;  // indices into `which` that go to the optimizer
  std::vector<trajopt::TrajoptProblem> tp;
  for (size_t k = 0; k < which.size(); ++k) {
    const Problem& p = problems[which[k]];
    if (args.precheck &&
        (SpherePenetration(s, p.start) > 0.0 || SpherePenetration(s, p.goal) > 0.0))
      continue;
    posed.push_back(static_cast<int>(k));
    tp.push_back(trajopt::TrajoptProblem::ToConfiguration(p.start, p.goal));
  }
  std::vector<trajopt::TrajoptResult> r =
      OrDie(trajopt::OptimizeTrajectories(*s.vkc, tp, o), "OptimizeTrajectories");
  // Retry set: optimizer failures and (validate_retry) successes that the
  // exact check rejects — the service's plan-then-validate loop.
  std::vector<int> failed;
  Data vdata(s.vkc->model);
  for (size_t k = 0; k < r.size(); ++k) {
    const bool ok = r[k].outcome == trajopt::TrajoptOutcome::kSuccess &&
                    (!args.validate_retry ||
                     ValidPath(s, problems[which[posed[k]]], r[k].waypoints, mo, vdata));
    if (!ok) failed.push_back(static_cast<int>(k));
  }
  if (args.verbose) {
    for (size_t k = 0; k < r.size(); ++k) {
      std::printf("  [%d] %s seeds %d iters %d %.1f ms: %s\n", which[posed[k]],
                  std::string(TrajoptOutcomeName(r[k].outcome)).c_str(), r[k].seeds_tried,
                  r[k].total_iterations, 1e3 * r[k].solve_time_s, r[k].message.c_str());
    }
  }
  std::vector<bool> retried(r.size(), false);
  if (!failed.empty() && args.retry_seeds > 0) {
    // Seed 0 of a retry would again be the linear interpolation that the
    // first attempt already tried, so the retry's warm start is that line
    // plus a sine bump with ε_i ~ N(0, retry_sigma²), clamped to the limits
    // (the optimizer's own seeds s ≥ 1 perturb around it).
    std::vector<trajopt::TrajoptProblem> again;
    const Model& m = s.vkc->model;
    const int T = o.num_waypoints;
    for (const int k : failed) {
      trajopt::TrajoptProblem q = tp[k];
      std::mt19937_64 rng(random_seed * 7919 + k);
      std::normal_distribution<double> normal(0.0, args.retry_sigma);
      Eigen::VectorXd eps(m.num_dofs);
      for (int d = 0; d < m.num_dofs; ++d) eps[d] = normal(rng);
      q.initial_trajectory.resize(m.num_dofs, T);
      for (int t = 0; t < T; ++t) {
        const double a = static_cast<double>(t) / (T - 1);
        Eigen::VectorXd x = q.start + a * (q.goal - q.start) + std::sin(M_PI * a) * eps;
        q.initial_trajectory.col(t) = x.cwiseMax(m.lower).cwiseMin(m.upper);
      }
      again.push_back(std::move(q));
    }
    o.num_seeds = args.retry_seeds;
    o.seed_perturbation = args.retry_sigma;
    o.random_seed = random_seed ^ 0x9e3779b97f4a7c15ull;
    std::vector<trajopt::TrajoptResult> r2 =
        OrDie(trajopt::OptimizeTrajectories(*s.vkc, again, o), "retry");
    for (size_t j = 0; j < failed.size(); ++j) {
      r[failed[j]] = std::move(r2[j]);
      retried[failed[j]] = true;
    }
  }
  const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  std::vector<Outcome> out(which.size());
  for (Outcome& x : out) x.ms = ms;
  for (size_t k = 0; k < r.size(); ++k) {
    Outcome& x = out[posed[k]];
    x.planner_ok = r[k].outcome == trajopt::TrajoptOutcome::kSuccess;
    x.retried = retried[k];
    x.path = std::move(r[k].waypoints);
    if (r[k].timed) x.samples = std::move(r[k].timed->samples);
    x.waypoints = static_cast<int>(x.path.cols());
  }
  return out;
}

#if AUTOMOMA_HAVE_OMPL
// The peer of the header comment (bench/franka_planning.h), in this file's Outcome.
class OmplPlanner {
 public:
  OmplPlanner(const Setup& s, const Args& args, const collision::MotionCheckOptions& mo)
      : peer_(*s.checker, {.time_s = args.ompl_time,
                           .motion_validator = args.ompl_motion,
                           .resolution = args.ompl_resolution,
                           .motion = mo}) {}

  Outcome Plan(const Problem& p) {
    bench::OmplPeerResult r = peer_.Plan(p.start, p.goal);
    Outcome o;
    o.ms = r.ms;
    o.planner_ok = r.solved;
    o.path = std::move(r.path);
    o.waypoints = static_cast<int>(o.path.cols());
    return o;
  }

 private:
  bench::OmplPeer peer_;
};
#endif

void PrintRow(const char* name, const Stats& st) {
  std::printf("%-8s %6d %9.1f%% %8.1f%% %11.1f%% %10.2f %10.2f %13.2f %8d\n", name, st.runs,
              100.0 * st.planner_ok / st.runs, 100.0 * st.valid / st.runs,
              100.0 * st.feasible_valid / std::max(1, st.feasible_runs), Percentile(st.ms, 0.5),
              Percentile(st.ms, 0.95), Percentile(st.ms_valid, 0.5), st.retried);
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = ParseArgs(argc, argv);
  const char* env = std::getenv("AUTOMOMA_SHARED_ASSETS");
  const std::string assets = env && *env ? env : AUTOMOMA_SHARED_ASSETS_DIR;
  if (!std::filesystem::exists(assets + "/franka_panda_curobo/franka_panda.urdf")) {
    std::printf(
        "bench_plan_franka: skipped, %s/franka_panda_curobo/franka_panda.urdf not found "
        "(set AUTOMOMA_SHARED_ASSETS)\n",
        assets.c_str());
    return 0;
  }
#if !AUTOMOMA_HAVE_OMPL
  std::printf(
      "bench_plan_franka: built without OMPL (install libompl-dev and reconfigure); only trajopt "
      "runs\n");
#else
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  ompl::RNG::setSeed(args.seed);
#endif
  const auto t_setup = Clock::now();
  const Setup s = MakeSetup(assets, args);
  collision::MotionCheckOptions mo;
  mo.resolution = args.val_res;
  int drawn = 0;
  const std::vector<Problem> problems =
      MakeProblems(s, std::max(args.problems, args.batch), args.seed, mo, &drawn);
  const double setup_s = std::chrono::duration<double>(Clock::now() - t_setup).count();
  int infeasible_for_spheres = 0;
  std::vector<bool> sphere_feasible(problems.size());
  for (size_t i = 0; i < problems.size(); ++i) {
    const double a = SpherePenetration(s, problems[i].start),
                 b = SpherePenetration(s, problems[i].goal);
    sphere_feasible[i] = a <= 0.0 && b <= 0.0;
    infeasible_for_spheres += !sphere_feasible[i];
    if (args.verbose)
      std::printf("  problem %zu: sphere penetration start %.4f goal %.4f m\n", i, a, b);
  }
  std::printf(
      "Franka (7 DoF, fingers locked), %zu world shapes, ESDF %.0f mm, %d spheres, %d self pairs, "
      "%d exact self geometry pairs\n",
      s.world.elements.size(), 1e3 * args.esdf_res, s.spheres->num_spheres, s.self->num_pairs(),
      s.checker->num_self_pairs());
  std::printf(
      "%zu problems (seed %u; %d configurations drawn for them, free by ExactChecker; straight "
      "line collides); "
      "%d with a start or goal that penetrates the sphere model; setup %.1f s\n",
      problems.size(), args.seed, drawn, infeasible_for_spheres, setup_s);
  std::printf(
      "trajopt: T = 32, dt = 0.15 s, banded LM %d iterations, %d seeds (sigma %.2f), retry with %d "
      "(sigma %.2f), sphere precheck %s, validate-retry %s, sphere buffer %.1f mm; ompl: "
      "RRTConnect, %.1f s limit, simplifySolution, motion validator %s",
      args.iters, args.seeds, args.sigma, args.retry_seeds, args.retry_sigma,
      args.precheck ? "on" : "off", args.validate_retry ? "on" : "off", 1e3 * args.sphere_buffer,
      args.ompl_time, args.ompl_motion.c_str());
  if (args.ompl_motion != "exact")
    std::printf(" (resolution %.4f of the extent)", args.ompl_resolution);
  std::printf("; validation CheckMotion %.0f mm\n\n", 1e3 * args.val_res);

  Data data(s.vkc->model);
  const int single = std::min<int>(args.problems, static_cast<int>(problems.size()));
  // ---- Single problems.
  Stats ours, peer;
  double ours_wp = 0.0, peer_wp = 0.0;
  int spline_checked = 0, spline_valid = 0;
  for (int i = 0; i < single; ++i) {
    Outcome o = PlanTrajopt(s, problems, {i}, args, 1, 1000 + i, mo)[0];
    std::string why;
    o.valid = o.planner_ok && ValidPath(s, problems[i], o.path, mo, data, &why);
    if (args.verbose && o.planner_ok && !o.valid)
      std::printf("  problem %d: trajopt path invalid: %s\n", i, why.c_str());
    if (o.valid && o.samples.cols() >= 2) {
      ++spline_checked;
      spline_valid += ValidPath(s, problems[i], o.samples, mo, data);
    }
    ours.Add(o, sphere_feasible[i]);
    if (o.valid) ours_wp += o.waypoints;
  }
#if AUTOMOMA_HAVE_OMPL
  {
    OmplPlanner planner(s, args, mo);
    for (int i = 0; i < single; ++i) {
      Outcome o = planner.Plan(problems[i]);
      o.valid = o.planner_ok && ValidPath(s, problems[i], o.path, mo, data);
      peer.Add(o, sphere_feasible[i]);
      if (o.valid) peer_wp += o.waypoints;
    }
  }
#endif
  std::printf(
      "single problems, 1 thread (latency over all problems; success = valid paths only)\n");
  std::printf("%-8s %6s %10s %9s %12s %10s %10s %13s %8s\n", "planner", "runs", "reported", "valid",
              "valid_feas", "median_ms", "p95_ms", "median_ok_ms", "retried");
  PrintRow("trajopt", ours);
  if (peer.runs > 0) PrintRow("ompl", peer);
  std::printf("valid_feas: among the %d problems whose start and goal clear the sphere model\n",
              ours.feasible_runs);
  std::printf(
      "trajopt's time-scaled spline (resampled at 20 ms) also valid: %d of %d valid plans\n",
      spline_valid, spline_checked);
  std::printf("waypoints per valid path: trajopt %.1f, ompl %.1f (after simplification)\n",
              ours_wp / std::max(1, ours.valid), peer_wp / std::max(1, peer.valid));
  if (peer.runs > 0) {
    std::printf("ratio ompl / trajopt: median %.2fx, p95 %.2fx; success %.1f%% vs %.1f%%\n",
                Percentile(peer.ms, 0.5) / Percentile(ours.ms, 0.5),
                Percentile(peer.ms, 0.95) / Percentile(ours.ms, 0.95),
                100.0 * peer.valid / peer.runs, 100.0 * ours.valid / ours.runs);
  }
  if (peer.runs > 0) {
    std::printf("ratio ompl / trajopt, median over valid plans only: %.2fx\n",
                Percentile(peer.ms_valid, 0.5) / Percentile(ours.ms_valid, 0.5));
  }
  std::printf(
      "vs cuRobo's reported 31 ms median at 99.85%% (workstation GPU, its own benchmark), median "
      "over valid "
      "plans: trajopt %.2fx, ompl %.2fx\n",
      Percentile(ours.ms_valid, 0.5) / 31.0,
      peer.runs > 0 ? Percentile(peer.ms_valid, 0.5) / 31.0 : std::nan(""));

  // ---- Batch.
  const int nb = std::min<int>(args.batch, static_cast<int>(problems.size()));
  std::vector<int> which(nb);
  for (int i = 0; i < nb; ++i) which[i] = i;
  std::printf("\nbatch of %d problems, %d threads (wall time of the whole batch)\n", nb,
              args.threads);
  {
    const auto t0 = Clock::now();
    std::vector<Outcome> r = PlanTrajopt(s, problems, which, args, args.threads, 77, mo);
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    int valid = 0, ok = 0;
    for (int i = 0; i < nb; ++i) {
      ok += r[i].planner_ok;
      valid += r[i].planner_ok && ValidPath(s, problems[i], r[i].path, mo, data);
    }
    std::printf("  trajopt  %8.1f ms  %6.1f plans/s  reported %d/%d  valid %d/%d\n", 1e3 * wall,
                nb / wall, ok, nb, valid, nb);
#if AUTOMOMA_HAVE_OMPL
    const double ours_wall = wall;
    std::vector<Outcome> pr(nb);
    std::atomic<int> next{0};
    const auto t1 = Clock::now();
    std::vector<std::thread> pool;
    for (int t = 0; t < std::max(1, args.threads); ++t) {
      pool.emplace_back([&] {
        OmplPlanner planner(s, args, mo);
        for (int i = next++; i < nb; i = next++) pr[i] = planner.Plan(problems[i]);
      });
    }
    for (std::thread& th : pool) th.join();
    const double pwall = std::chrono::duration<double>(Clock::now() - t1).count();
    int pvalid = 0, pok = 0;
    for (int i = 0; i < nb; ++i) {
      pok += pr[i].planner_ok;
      pvalid += pr[i].planner_ok && ValidPath(s, problems[i], pr[i].path, mo, data);
    }
    std::printf("  ompl     %8.1f ms  %6.1f plans/s  reported %d/%d  valid %d/%d\n", 1e3 * pwall,
                nb / pwall, pok, nb, pvalid, nb);
    std::printf("  ratio ompl / trajopt batch wall time: %.2fx\n", pwall / ours_wall);
#endif
  }
  return 0;
}
