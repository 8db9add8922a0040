// VKC throughput: the 11-DoF summit_franka + wall_cabinet door VKC
// (configs/robots/summit_franka.yaml, configs/objects/wall_cabinet.yaml,
// grasp 0; x = [base_x, base_y, base_yaw, 7 arm joints, door_joint]).
// One configuration per call, single thread, configurations per second.
//
//   BM_Vkc_FkAllLinks               ForwardKinematics of every VKC link
//   BM_Vkc_ChainResidual            FK + h_chain (6 rows, fixed constraint)
//   BM_Vkc_ChainResidualJacobian    FK + h_chain + its analytic 6 × 11 Jacobian
//   BM_Vkc_FkAllLinksFixedLinkJac   FK + PointJacobian of the world-fixed link
//   BM_Kdl_FkChainFixedLinkJac      orocos KDL on the chain root → world-fixed
//                                   link (ChainFkSolverPos_recursive, all
//                                   segment frames, + ChainJntToJacSolver)
//   BM_Kdl_FkChain                  KDL FK only
// KDL sees only the chain (no finger/wheel branches); ours computes every
// link. At start-up KDL's fixed-link pose and Jacobian are checked against
// ours on every configuration (1e-9), so both sides compute the same thing.
//
// Run: build-vkc/bin/bench_vkc [--benchmark_filter=...]

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "engine/kinematics/model.h"
#include "engine/kinematics/robot.h"
#include "engine/objects/object_config.h"
#include "engine/vkc/chain_constraint.h"
#include "engine/vkc/vkc.h"

namespace {

using namespace automoma;

constexpr int kNumConfigurations = 1024;

struct Setup {
  Vkc vkc;
  Eigen::MatrixXd Q;            // num_dofs × kNumConfigurations
  KDL::Chain chain;             // root → world-fixed link
  std::vector<int> chain_dofs;  // VKC DoF of each KDL joint
  std::vector<KDL::JntArray> q_kdl;
};

Setup* g_setup = nullptr;

KDL::Frame ToKdl(const Eigen::Isometry3d& X) {
  KDL::Frame F;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) F.M(r, c) = X.linear()(r, c);
    F.p[r] = X.translation()[r];
  }
  return F;
}

// KDL chain along the VKC tree (locked joints already fixed) from the root to
// `tip`: segment = joint about its axis through the joint origin (in the
// parent frame), then the joint origin X_PJ, i.e. X_PJ · M(axis, q).
KDL::Chain ChainTo(const Vkc& vkc, const std::string& tip, std::vector<int>& chain_dofs) {
  const KinematicTree& tree = vkc.tree;
  std::vector<const JointDescription*> path;
  for (std::string link = tip; link != tree.root_link;) {
    const JointDescription* j = tree.ParentJoint(link);
    path.insert(path.begin(), j);
    link = j->parent_link;
  }
  KDL::Chain chain;
  for (const JointDescription* j : path) {
    const KDL::Frame F = ToKdl(j->X_PJ);
    KDL::Joint joint(j->name, KDL::Joint::Fixed);
    if (j->type != JointType::kFixed) {
      const KDL::Vector axis = F.M * KDL::Vector(j->axis.x(), j->axis.y(), j->axis.z());
      joint = KDL::Joint(
          j->name, F.p, axis,
          j->type == JointType::kPrismatic ? KDL::Joint::TransAxis : KDL::Joint::RotAxis);
      chain_dofs.push_back(vkc.model.DofIndex(j->name));
    }
    chain.addSegment(KDL::Segment(j->child_link, joint, F));
  }
  return chain;
}

absl::Status MakeSetup(Setup& s) {
  const std::string root = AUTOMOMA_SOURCE_DIR;
  auto robot = LoadRobotConfig(root + "/configs/robots/summit_franka.yaml");
  if (!robot.ok()) return robot.status();
  auto object = LoadObjectConfig(root + "/configs/objects/wall_cabinet.yaml");
  if (!object.ok()) return object.status();
  VkcTask task;
  task.fixed_link = object->fixed_link;
  task.X_WO.translation() = Eigen::Vector3d(1.2, 0.0, 1.3);
  task.X_WO.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  task.object_joint_values = object->default_joint_values;
  task.grasp_link = object->grasps.at(0).link;
  task.X_HE = object->grasps.at(0).X_HG;
  task.task_joints = object->task_joints;
  auto vkc = BuildVkc(MakeVkcRobot(*robot), object->tree, task);
  if (!vkc.ok()) return vkc.status();
  s.vkc = *std::move(vkc);
  const Model& m = s.vkc.model;
  std::mt19937 rng(123);
  s.Q.resize(m.num_dofs, kNumConfigurations);
  for (int k = 0; k < kNumConfigurations; ++k) {
    for (int d = 0; d < m.num_dofs; ++d) {
      const double lo = std::isfinite(m.lower[d]) ? m.lower[d] : -3.14;
      const double hi = std::isfinite(m.upper[d]) ? m.upper[d] : 3.14;
      s.Q(d, k) = std::uniform_real_distribution<double>(lo, hi)(rng);
    }
  }
  s.chain = ChainTo(s.vkc, m.link_names[s.vkc.fixed_link], s.chain_dofs);
  for (int k = 0; k < kNumConfigurations; ++k) {
    KDL::JntArray q(s.chain.getNrOfJoints());
    for (size_t i = 0; i < s.chain_dofs.size(); ++i) q(i) = s.Q(s.chain_dofs[i], k);
    s.q_kdl.push_back(q);
  }

  // Cross-check: KDL and ours agree on the world-fixed link's pose and Jacobian.
  Data data(m);
  Matrix6Xd J(6, m.num_dofs);
  KDL::ChainFkSolverPos_recursive fk(s.chain);
  KDL::ChainJntToJacSolver jac_solver(s.chain);
  KDL::Frame F;
  KDL::Jacobian jac(s.chain.getNrOfJoints());
  double err = 0.0;
  for (int k = 0; k < kNumConfigurations; ++k) {
    ForwardKinematics(m, data, s.Q.col(k), s.vkc.X_W_robot_root);
    PointJacobian(m, data, s.vkc.fixed_link, Eigen::Vector3d::Zero(), J);
    fk.JntToCart(s.q_kdl[k], F);
    jac_solver.JntToJac(s.q_kdl[k], jac);
    const Eigen::Isometry3d& X = data.X_WL[s.vkc.fixed_link];
    for (int r = 0; r < 3; ++r) {
      err = std::max(err, std::abs(F.p[r] - X.translation()[r]));
      for (int c = 0; c < 3; ++c) err = std::max(err, std::abs(F.M(r, c) - X.linear()(r, c)));
    }
    for (size_t i = 0; i < s.chain_dofs.size(); ++i) {
      for (int r = 0; r < 6; ++r) err = std::max(err, std::abs(jac(r, i) - J(r, s.chain_dofs[i])));
    }
  }
  if (err > 1e-9) return absl::InternalError(absl::StrCat("KDL and ours disagree by ", err));
  std::printf(
      "VKC '%s': %d DoF, %d links; KDL chain %u segments, %u joints; KDL vs ours max |diff| = "
      "%.1e\n",
      s.vkc.tree.name.c_str(), m.num_dofs, m.num_links, s.chain.getNrOfSegments(),
      s.chain.getNrOfJoints(), err);
  return absl::OkStatus();
}

void BM_Vkc_FkAllLinks(benchmark::State& state) {
  const Vkc& vkc = g_setup->vkc;
  Data data(vkc.model);
  int k = 0;
  for (auto _ : state) {
    ForwardKinematics(vkc.model, data, g_setup->Q.col(k), vkc.X_W_robot_root);
    benchmark::DoNotOptimize(data.X_WL.data());
    benchmark::ClobberMemory();
    k = (k + 1) % kNumConfigurations;
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_Vkc_ChainResidual(benchmark::State& state) {
  const Vkc& vkc = g_setup->vkc;
  ChainWorkspace ws(vkc);
  Eigen::VectorXd r(vkc.num_residuals());
  int k = 0;
  for (auto _ : state) {
    ChainResidual(vkc, ws, g_setup->Q.col(k), r);
    benchmark::DoNotOptimize(r.data());
    benchmark::ClobberMemory();
    k = (k + 1) % kNumConfigurations;
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_Vkc_ChainResidualJacobian(benchmark::State& state) {
  const Vkc& vkc = g_setup->vkc;
  ChainWorkspace ws(vkc);
  Eigen::VectorXd r(vkc.num_residuals());
  Eigen::MatrixXd J(vkc.num_residuals(), vkc.num_dofs());
  int k = 0;
  for (auto _ : state) {
    ChainResidual(vkc, ws, g_setup->Q.col(k), r, J);
    benchmark::DoNotOptimize(J.data());
    benchmark::ClobberMemory();
    k = (k + 1) % kNumConfigurations;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["dofs"] = vkc.num_dofs();
  state.counters["links"] = vkc.model.num_links;
}

void BM_Vkc_FkAllLinksFixedLinkJac(benchmark::State& state) {
  const Vkc& vkc = g_setup->vkc;
  Data data(vkc.model);
  Matrix6Xd J(6, vkc.num_dofs());
  int k = 0;
  for (auto _ : state) {
    ForwardKinematics(vkc.model, data, g_setup->Q.col(k), vkc.X_W_robot_root);
    PointJacobian(vkc.model, data, vkc.fixed_link, Eigen::Vector3d::Zero(), J);
    benchmark::DoNotOptimize(J.data());
    benchmark::ClobberMemory();
    k = (k + 1) % kNumConfigurations;
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_Kdl_FkChainFixedLinkJac(benchmark::State& state) {
  KDL::ChainFkSolverPos_recursive fk(g_setup->chain);
  KDL::ChainJntToJacSolver jac_solver(g_setup->chain);
  std::vector<KDL::Frame> frames(g_setup->chain.getNrOfSegments());
  KDL::Jacobian jac(g_setup->chain.getNrOfJoints());
  int k = 0;
  for (auto _ : state) {
    fk.JntToCart(g_setup->q_kdl[k], frames);
    jac_solver.JntToJac(g_setup->q_kdl[k], jac);
    benchmark::DoNotOptimize(jac.data.data());
    benchmark::DoNotOptimize(frames.data());
    benchmark::ClobberMemory();
    k = (k + 1) % kNumConfigurations;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["segments"] = g_setup->chain.getNrOfSegments();
}

void BM_Kdl_FkChain(benchmark::State& state) {
  KDL::ChainFkSolverPos_recursive fk(g_setup->chain);
  std::vector<KDL::Frame> frames(g_setup->chain.getNrOfSegments());
  int k = 0;
  for (auto _ : state) {
    fk.JntToCart(g_setup->q_kdl[k], frames);
    benchmark::DoNotOptimize(frames.data());
    benchmark::ClobberMemory();
    k = (k + 1) % kNumConfigurations;
  }
  state.SetItemsProcessed(state.iterations());
}

class SummaryReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.error_occurred) continue;
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name == "median") {
        cpu_ns_[r.run_name.str()] = r.GetAdjustedCPUTime();
        median_.insert(r.run_name.str());
      } else if (r.run_type == Run::RT_Iteration && !median_.contains(r.run_name.str())) {
        cpu_ns_[r.run_name.str()] = r.GetAdjustedCPUTime();
      }
    }
  }
  void Print() const {
    std::printf("\nconfigurations per second (one core):\n");
    for (const auto& [name, ns] : cpu_ns_)
      std::printf("  %-34s %12.0f /s  (%.1f ns)\n", name.c_str(), 1e9 / ns, ns);
    auto a = cpu_ns_.find("BM_Vkc_FkAllLinksFixedLinkJac");
    auto b = cpu_ns_.find("BM_Kdl_FkChainFixedLinkJac");
    if (a != cpu_ns_.end() && b != cpu_ns_.end()) {
      std::printf("  FK + fixed-link Jacobian: ours/KDL speed ratio = %.2fx\n",
                  b->second / a->second);
    }
    a = cpu_ns_.find("BM_Vkc_FkAllLinks");
    b = cpu_ns_.find("BM_Kdl_FkChain");
    if (a != cpu_ns_.end() && b != cpu_ns_.end()) {
      std::printf("  FK only:                  ours/KDL speed ratio = %.2fx\n",
                  b->second / a->second);
    }
  }

 private:
  std::map<std::string, double> cpu_ns_;
  std::set<std::string> median_;
};

}  // namespace

int main(int argc, char** argv) {
  Setup setup;
  if (const absl::Status status = MakeSetup(setup); !status.ok()) {
    std::fprintf(stderr, "bench_vkc: %s\n", std::string(status.message()).c_str());
    return 1;
  }
  g_setup = &setup;
  benchmark::RegisterBenchmark("BM_Vkc_FkAllLinks", BM_Vkc_FkAllLinks);
  benchmark::RegisterBenchmark("BM_Vkc_ChainResidual", BM_Vkc_ChainResidual);
  benchmark::RegisterBenchmark("BM_Vkc_ChainResidualJacobian", BM_Vkc_ChainResidualJacobian);
  benchmark::RegisterBenchmark("BM_Vkc_FkAllLinksFixedLinkJac", BM_Vkc_FkAllLinksFixedLinkJac);
  benchmark::RegisterBenchmark("BM_Kdl_FkChainFixedLinkJac", BM_Kdl_FkChainFixedLinkJac);
  benchmark::RegisterBenchmark("BM_Kdl_FkChain", BM_Kdl_FkChain);
  benchmark::Initialize(&argc, argv);
  SummaryReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.Print();
  benchmark::Shutdown();
  return 0;
}
