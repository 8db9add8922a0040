// Kinematics throughput: FK of all links + the end-effector Jacobian, one
// configuration per call, single thread, configurations per second per core.
// Ours (engine/kinematics) against orocos KDL's ChainFkSolverPos_recursive
// (all segment frames in one pass) + ChainJntToJacSolver on the same chain,
// measured in the same run; the ratio is printed at the end.
//
//   7-DoF Panda: ../shared/assets/franka_panda_curobo/franka_panda.urdf
//     (fingers locked at 0.04; EE = panda_hand). Skipped when absent.
//   10-DoF summit_franka: configs/robots/summit_franka.yaml (virtual planar
//     base + 7-DoF arm, wheels and fingers locked; EE = panda_tcp).
// Note: ours computes every link of the tree (Panda: 15 links incl. fingers
// and extra frames), KDL only the root → EE chain (Panda: 11 segments).
//
// Run: build-kin/bin/bench_kinematics [--benchmark_filter=...]

#include <benchmark/benchmark.h>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "engine/kinematics/model.h"
#include "engine/kinematics/robot.h"
#include "engine/kinematics/urdf_loader.h"

namespace {

using namespace automoma;

constexpr int kNumConfigurations = 1024;

// KDL chain from the tree's root to `tip`, built from the KinematicTree (the
// tree itself is cross-checked against an independent urdfdom → KDL
// conversion in tests/kinematics/fk_kdl_test.cc). Locked joints become fixed
// segments at their value, mimic joints are not on these chains.
KDL::Chain ChainTo(const KinematicTree& tree, const std::string& tip,
                   const std::map<std::string, double>& locked,
                   std::vector<std::string>& dof_names) {
  std::vector<const JointDescription*> path;
  for (std::string link = tip; link != tree.root_link;) {
    const JointDescription* j = tree.ParentJoint(link);
    path.insert(path.begin(), j);
    link = j->parent_link;
  }
  auto frame = [](const Eigen::Isometry3d& X) {
    KDL::Frame F;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) F.M(r, c) = X.linear()(r, c);
      F.p[r] = X.translation()[r];
    }
    return F;
  };
  KDL::Chain chain;
  for (const JointDescription* j : path) {
    Eigen::Isometry3d X_PJ = j->X_PJ;
    auto lock = locked.find(j->name);
    KDL::Joint joint(j->name, KDL::Joint::Fixed);
    if (j->type != JointType::kFixed && lock == locked.end()) {
      const KDL::Frame F = frame(X_PJ);
      const KDL::Vector axis = F.M * KDL::Vector(j->axis.x(), j->axis.y(), j->axis.z());
      joint = KDL::Joint(
          j->name, F.p, axis,
          j->type == JointType::kPrismatic ? KDL::Joint::TransAxis : KDL::Joint::RotAxis);
      dof_names.push_back(j->name);
    } else if (lock != locked.end()) {
      Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
      if (j->type == JointType::kPrismatic)
        M.translation() = j->axis * lock->second;
      else
        M.linear() = Eigen::AngleAxisd(lock->second, j->axis).toRotationMatrix();
      X_PJ = X_PJ * M;
    }
    chain.addSegment(KDL::Segment(j->child_link, joint, frame(X_PJ)));
  }
  return chain;
}

struct Case {
  std::string name;
  Model model;
  int ee = -1;
  KDL::Chain chain;
  Eigen::MatrixXd Q;  // num_dofs × kNumConfigurations, model DoF order
  std::vector<KDL::JntArray> q_kdl;
};

std::vector<std::unique_ptr<Case>>& Cases() {
  static std::vector<std::unique_ptr<Case>> cases;
  return cases;
}

void AddCase(const std::string& name, const KinematicTree& tree, Model model, const std::string& ee,
             const std::map<std::string, double>& locked) {
  auto c = std::make_unique<Case>();
  c->name = name;
  c->model = std::move(model);
  c->ee = c->model.LinkIndex(ee);
  std::vector<std::string> chain_dofs;
  c->chain = ChainTo(tree, ee, locked, chain_dofs);
  std::mt19937 rng(123);
  c->Q.resize(c->model.num_dofs, kNumConfigurations);
  for (int k = 0; k < kNumConfigurations; ++k) {
    for (int d = 0; d < c->model.num_dofs; ++d) {
      const double lo = std::isfinite(c->model.lower[d]) ? c->model.lower[d] : -3.14;
      const double hi = std::isfinite(c->model.upper[d]) ? c->model.upper[d] : 3.14;
      c->Q(d, k) = std::uniform_real_distribution<double>(lo, hi)(rng);
    }
    KDL::JntArray q(c->chain.getNrOfJoints());
    for (size_t i = 0; i < chain_dofs.size(); ++i) q(i) = c->Q(c->model.DofIndex(chain_dofs[i]), k);
    c->q_kdl.push_back(q);
  }
  Cases().push_back(std::move(c));
}

void BM_Ours_FkAllLinksAndEeJacobian(benchmark::State& state, const Case* c) {
  Data data(c->model);
  Matrix6Xd J(6, c->model.num_dofs);
  int k = 0;
  for (auto _ : state) {
    ForwardKinematics(c->model, data, c->Q.col(k));
    PointJacobian(c->model, data, c->ee, Eigen::Vector3d::Zero(), J);
    benchmark::DoNotOptimize(J.data());
    benchmark::ClobberMemory();
    k = (k + 1) % kNumConfigurations;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["links"] = c->model.num_links;
  state.counters["dofs"] = c->model.num_dofs;
}

void BM_Kdl_FkAllSegmentsAndEeJacobian(benchmark::State& state, const Case* c) {
  KDL::ChainFkSolverPos_recursive fk(c->chain);
  KDL::ChainJntToJacSolver jac_solver(c->chain);
  std::vector<KDL::Frame> frames(c->chain.getNrOfSegments());
  KDL::Jacobian jac(c->chain.getNrOfJoints());
  int k = 0;
  for (auto _ : state) {
    fk.JntToCart(c->q_kdl[k], frames);
    jac_solver.JntToJac(c->q_kdl[k], jac);
    benchmark::DoNotOptimize(jac.data.data());
    benchmark::DoNotOptimize(frames.data());
    benchmark::ClobberMemory();
    k = (k + 1) % kNumConfigurations;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["links"] = c->chain.getNrOfSegments();
  state.counters["dofs"] = c->chain.getNrOfJoints();
}

void BM_Ours_FkAllLinks(benchmark::State& state, const Case* c) {
  Data data(c->model);
  int k = 0;
  for (auto _ : state) {
    ForwardKinematics(c->model, data, c->Q.col(k));
    benchmark::DoNotOptimize(data.X_WL.data());
    benchmark::ClobberMemory();
    k = (k + 1) % kNumConfigurations;
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_Kdl_FkAllSegments(benchmark::State& state, const Case* c) {
  KDL::ChainFkSolverPos_recursive fk(c->chain);
  std::vector<KDL::Frame> frames(c->chain.getNrOfSegments());
  int k = 0;
  for (auto _ : state) {
    fk.JntToCart(c->q_kdl[k], frames);
    benchmark::DoNotOptimize(frames.data());
    benchmark::ClobberMemory();
    k = (k + 1) % kNumConfigurations;
  }
  state.SetItemsProcessed(state.iterations());
}

// The batch entry point (one thread): FK + EE Jacobian for 1024 columns per call.
void BM_Ours_BatchFkJacobian1024(benchmark::State& state, const Case* c) {
  std::vector<Eigen::Isometry3d> X;
  Eigen::MatrixXd J;
  for (auto _ : state) {
    ForwardKinematicsJacobianBatch(c->model, c->Q, c->ee, Eigen::Vector3d::Zero(), X, J, 1);
    benchmark::DoNotOptimize(J.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kNumConfigurations);
}

// Collects per-iteration CPU times to print the ours/KDL ratio.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.error_occurred) continue;
      // With --benchmark_repetitions the median aggregate wins over single runs.
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name == "median") {
        cpu_ns_[r.run_name.function_name] = r.GetAdjustedCPUTime();
        median_.insert(r.run_name.function_name);
      } else if (r.run_type == Run::RT_Iteration && !median_.contains(r.run_name.function_name)) {
        cpu_ns_[r.run_name.function_name] = r.GetAdjustedCPUTime();
      }
    }
  }
  void PrintRatios() const {
    std::printf(
        "\nconfigurations per second per core (FK of all links + EE Jacobian unless noted):\n");
    for (const auto& c : Cases()) {
      for (const auto& [ours, theirs, what] :
           {std::tuple{"BM_Ours_FkAllLinksAndEeJacobian/", "BM_Kdl_FkAllSegmentsAndEeJacobian/",
                       "FK+Jacobian"},
            std::tuple{"BM_Ours_FkAllLinks/", "BM_Kdl_FkAllSegments/", "FK only"}}) {
        auto a = cpu_ns_.find(std::string(ours) + c->name);
        auto b = cpu_ns_.find(std::string(theirs) + c->name);
        if (a == cpu_ns_.end() || b == cpu_ns_.end()) continue;
        std::printf("  %-14s %-12s ours %10.0f /s   KDL %10.0f /s   ratio ours/KDL = %.2fx\n",
                    c->name.c_str(), what, 1e9 / a->second, 1e9 / b->second, b->second / a->second);
      }
    }
  }

 private:
  std::map<std::string, double> cpu_ns_;
  std::set<std::string> median_;
};

}  // namespace

int main(int argc, char** argv) {
  const char* env = std::getenv("AUTOMOMA_SHARED_ASSETS");
  const std::filesystem::path shared = env && *env ? env : AUTOMOMA_SHARED_ASSETS_DIR;
  const std::string panda = (shared / "franka_panda_curobo/franka_panda.urdf").string();
  if (std::filesystem::exists(panda)) {
    UrdfLoadOptions options;
    options.missing_mesh = MissingMeshPolicy::kIgnore;
    absl::StatusOr<KinematicTree> tree = LoadUrdfFile(panda, options);
    CompileOptions compile;
    compile.locked_joints = {{"panda_finger_joint1", 0.04}, {"panda_finger_joint2", 0.04}};
    absl::StatusOr<Model> model =
        tree.ok() ? CompileModel(*tree, compile) : absl::StatusOr<Model>(tree.status());
    if (!model.ok()) {
      std::fprintf(stderr, "panda: %s\n", std::string(model.status().message()).c_str());
      return 1;
    }
    AddCase("panda7", *tree, *std::move(model), "panda_hand", compile.locked_joints);
  } else {
    std::printf("panda7: skipped (%s not found)\n", panda.c_str());
  }
  const std::string summit =
      std::string(AUTOMOMA_SOURCE_DIR) + "/configs/robots/summit_franka.yaml";
  if (std::filesystem::exists(summit)) {
    absl::StatusOr<RobotDescription> robot = LoadRobotConfig(summit);
    if (!robot.ok()) {
      std::fprintf(stderr, "summit_franka: %s\n", std::string(robot.status().message()).c_str());
      return 1;
    }
    AddCase("summit_franka10", robot->tree, robot->model, robot->end_effector_link,
            robot->locked_joints);
  }
  for (const auto& c : Cases()) {
    benchmark::RegisterBenchmark(("BM_Ours_FkAllLinksAndEeJacobian/" + c->name).c_str(),
                                 BM_Ours_FkAllLinksAndEeJacobian, c.get());
    benchmark::RegisterBenchmark(("BM_Kdl_FkAllSegmentsAndEeJacobian/" + c->name).c_str(),
                                 BM_Kdl_FkAllSegmentsAndEeJacobian, c.get());
    benchmark::RegisterBenchmark(("BM_Ours_FkAllLinks/" + c->name).c_str(), BM_Ours_FkAllLinks,
                                 c.get());
    benchmark::RegisterBenchmark(("BM_Kdl_FkAllSegments/" + c->name).c_str(), BM_Kdl_FkAllSegments,
                                 c.get());
    benchmark::RegisterBenchmark(("BM_Ours_BatchFkJacobian1024/" + c->name).c_str(),
                                 BM_Ours_BatchFkJacobian1024, c.get());
  }
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.PrintRatios();
  benchmark::Shutdown();
  return 0;
}
