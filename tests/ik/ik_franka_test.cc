// IK on the Franka Panda (shared assets; skipped when absent). Every returned
// solution is checked by an INDEPENDENT forward kinematics (orocos KDL built
// from the URDF text by tests/kinematics/kdl_reference) and against the
// joint limits. Targets are FK of uniform random valid configurations with
// fixed seeds, so they are reachable.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <random>
#include <thread>

#include "engine/ik/ik.h"
#include "engine/ik/ik_cluster.h"
#include "tests/common/status_matchers.h"
#include "tests/ik/ik_test_util.h"

namespace automoma {
namespace {

using ::automoma::testing::AxisError;
using ::automoma::testing::Franka;
using ::automoma::testing::PositionError;
using ::automoma::testing::RandomConfiguration;
using ::automoma::testing::RandomRotation;
using ::automoma::testing::RandomUnitVector;
using ::automoma::testing::RotationError;
using ::automoma::testing::WithinLimits;
using Clock = std::chrono::steady_clock;

class FrankaIk : public ::testing::Test {
 protected:
  void SetUp() override { LOAD_FRANKA_OR_SKIP(franka_); }

  // Reachable targets: KDL FK of random configurations.
  std::vector<Eigen::Isometry3d> Targets(int count, uint32_t seed) const {
    std::mt19937 rng(seed);
    std::vector<Eigen::Isometry3d> targets;
    for (int i = 0; i < count; ++i)
      targets.push_back(franka_.KdlPose(RandomConfiguration(franka_.model, rng)));
    return targets;
  }

  std::vector<IkGoal> Goals(const std::vector<Eigen::Isometry3d>& targets,
                            const PoseMask& mask = kFullPose) const {
    std::vector<IkGoal> goals(targets.size());
    for (size_t i = 0; i < targets.size(); ++i) {
      goals[i].poses.push_back(
          PoseTarget{franka_.hand, Eigen::Isometry3d::Identity(), targets[i], mask});
    }
    return goals;
  }

  Franka franka_;
};

TEST_F(FrankaIk, ThousandReachableTargetsAtLeast99PercentVerifiedByKdl) {
  const std::vector<Eigen::Isometry3d> targets = Targets(1000, 2024);
  IkOptions options;
  options.num_threads = 2;
  const Clock::time_point t0 = Clock::now();
  ASSERT_OK_AND_ASSIGN(const std::vector<IkResult> results,
                       SolveIk(franka_.model, Goals(targets), options));
  const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  ASSERT_EQ(results.size(), targets.size());
  int success = 0, solutions = 0;
  for (size_t t = 0; t < targets.size(); ++t) {
    const IkResult& r = results[t];
    EXPECT_TRUE(r.outcome == IkOutcome::kSuccess || r.outcome == IkOutcome::kIkFail)
        << IkOutcomeName(r.outcome);
    EXPECT_FALSE(r.interrupted);
    if (r.outcome != IkOutcome::kSuccess) continue;
    ++success;
    for (const IkSolution& s : r.solutions) {
      ++solutions;
      ASSERT_TRUE(s.q.allFinite());
      EXPECT_TRUE(WithinLimits(franka_.model, s.q)) << s.q.transpose();
      const Eigen::Isometry3d X = franka_.KdlPose(s.q);
      const double ep = PositionError(X, targets[t]), er = RotationError(X, targets[t]);
      EXPECT_LE(ep, options.tolerance.position) << "target " << t;
      EXPECT_LE(er, options.tolerance.rotation) << "target " << t;
      // The reported errors are the true ones.
      EXPECT_NEAR(s.position_error, ep, 1e-9);
      EXPECT_NEAR(s.rotation_error, er, 1e-9);
    }
  }
  EXPECT_GE(success, 990) << success << " of 1000";
  std::cout << "[ info ] Franka: " << success << "/1000 targets solved, " << solutions
            << " solutions, " << seconds << " s wall (2 threads)\n";
}

TEST_F(FrankaIk, StrictToleranceVerifiedByKdl) {
  const std::vector<Eigen::Isometry3d> targets = Targets(300, 77);
  IkOptions options;
  options.tolerance = IkTolerance::Strict();
  ASSERT_OK_AND_ASSIGN(const std::vector<IkResult> results,
                       SolveIk(franka_.model, Goals(targets), options));
  int success = 0;
  for (size_t t = 0; t < targets.size(); ++t) {
    if (results[t].outcome != IkOutcome::kSuccess) continue;
    ++success;
    const Eigen::VectorXd& q = results[t].solutions[0].q;
    EXPECT_TRUE(WithinLimits(franka_.model, q));
    EXPECT_LE(PositionError(franka_.KdlPose(q), targets[t]), 1e-3);
    EXPECT_LE(RotationError(franka_.KdlPose(q), targets[t]), 0.01);
  }
  EXPECT_GE(success, 297) << success << " of 300";
}

// Yaw-free: the target is a reachable pose turned about its own z by a
// random angle; only the hand's z axis and position must match.
TEST_F(FrankaIk, YawFreeTargets) {
  std::vector<Eigen::Isometry3d> targets = Targets(300, 5);
  std::mt19937 rng(9);
  for (Eigen::Isometry3d& X : targets) {
    X.linear() =
        X.linear() * Eigen::AngleAxisd(std::uniform_real_distribution<double>(-3.0, 3.0)(rng),
                                       Eigen::Vector3d::UnitZ())
                         .toRotationMatrix();
  }
  IkOptions options;
  ASSERT_OK_AND_ASSIGN(const std::vector<IkResult> results,
                       SolveIk(franka_.model, Goals(targets, FreeRotationAbout(2)), options));
  int success = 0, used_freedom = 0;
  for (size_t t = 0; t < targets.size(); ++t) {
    if (results[t].outcome != IkOutcome::kSuccess) continue;
    ++success;
    const IkSolution& s = results[t].solutions[0];
    const Eigen::Isometry3d X = franka_.KdlPose(s.q);
    EXPECT_LE(PositionError(X, targets[t]), options.tolerance.position);
    EXPECT_LE(AxisError(X, targets[t], 2), options.tolerance.rotation);
    EXPECT_NEAR(s.rotation_error, AxisError(X, targets[t], 2), 1e-7);
    if (RotationError(X, targets[t]) > 0.2) ++used_freedom;
  }
  EXPECT_GE(success, 297) << success << " of 300";
  EXPECT_GE(used_freedom, 200) << "the free yaw should differ from the target's";
}

TEST_F(FrankaIk, PositionOnlyTargets) {
  std::vector<Eigen::Isometry3d> targets = Targets(300, 6);
  std::mt19937 rng(10);
  for (Eigen::Isometry3d& X : targets) {
    X.linear() = RandomRotation(rng);  // irrelevant
  }
  ASSERT_OK_AND_ASSIGN(const std::vector<IkResult> results,
                       SolveIk(franka_.model, Goals(targets, kPositionOnly), IkOptions{}));
  int success = 0;
  for (size_t t = 0; t < targets.size(); ++t) {
    if (results[t].outcome != IkOutcome::kSuccess) continue;
    ++success;
    const IkSolution& s = results[t].solutions[0];
    EXPECT_LE(PositionError(franka_.KdlPose(s.q), targets[t]), 5e-3);
    EXPECT_EQ(s.rotation_error, 0.0);
  }
  EXPECT_EQ(success, 300);
}

// Free translation along the target's x axis (e.g. anywhere along a bar):
// targets slid along their own x by up to ±0.1 m.
TEST_F(FrankaIk, FreeTranslationAxis) {
  std::vector<Eigen::Isometry3d> targets = Targets(200, 11);
  std::mt19937 rng(12);
  for (Eigen::Isometry3d& X : targets) {
    X.translation() += std::uniform_real_distribution<double>(-0.1, 0.1)(rng) * X.linear().col(0);
  }
  const PoseMask mask = {false, true, true, true, true, true};
  ASSERT_OK_AND_ASSIGN(const std::vector<IkResult> results,
                       SolveIk(franka_.model, Goals(targets, mask), IkOptions{}));
  int success = 0;
  for (size_t t = 0; t < targets.size(); ++t) {
    if (results[t].outcome != IkOutcome::kSuccess) continue;
    ++success;
    const Eigen::Isometry3d X = franka_.KdlPose(results[t].solutions[0].q);
    const Eigen::Vector3d e_T =
        targets[t].linear().transpose() * (X.translation() - targets[t].translation());
    EXPECT_LE(e_T.tail<2>().norm(), 5e-3);
    EXPECT_LE(RotationError(X, targets[t]), 0.05);
  }
  EXPECT_GE(success, 198);
}

TEST_F(FrankaIk, UnreachableTargetsFailWithinBudgetWithoutNan) {
  std::mt19937 rng(3);
  std::vector<Eigen::Isometry3d> targets;
  for (int i = 0; i < 20; ++i) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = RandomRotation(rng);
    const Eigen::Vector3d dir = RandomUnitVector(rng);
    X.translation() =
        (1.5 + std::uniform_real_distribution<double>(0.0, 2.0)(rng)) * dir;  // reach is ~1.2 m
    targets.push_back(X);
  }
  IkOptions options;
  options.num_seeds = 64;
  options.time_budget_s = 20.0;
  const Clock::time_point t0 = Clock::now();
  ASSERT_OK_AND_ASSIGN(const std::vector<IkResult> results,
                       SolveIk(franka_.model, Goals(targets), options));
  const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  EXPECT_LT(seconds, options.time_budget_s);
  for (const IkResult& r : results) {
    EXPECT_EQ(r.outcome, IkOutcome::kIkFail);
    EXPECT_EQ(r.seeds_tried, options.num_seeds);
    EXPECT_TRUE(r.solutions.empty());
    EXPECT_FALSE(r.interrupted);
    EXPECT_TRUE(std::isfinite(r.solve_time_s));
  }
  std::cout << "[ info ] 20 unreachable targets x 64 seeds: " << seconds << " s\n";
}

TEST_F(FrankaIk, TimeBudgetStopsAnEndlessSearch) {
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(3.0, 0.0, 0.0);
  IkGoal goal;
  goal.poses.push_back(PoseTarget{franka_.hand, Eigen::Isometry3d::Identity(), far, kFullPose});
  IkOptions options;
  options.num_seeds = 100000000;
  options.time_budget_s = 0.05;
  const Clock::time_point t0 = Clock::now();
  ASSERT_OK_AND_ASSIGN(const std::vector<IkResult> results,
                       SolveIk(franka_.model, std::vector<IkGoal>{goal}, options));
  const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  EXPECT_EQ(results[0].outcome, IkOutcome::kTimedOut);
  EXPECT_TRUE(results[0].interrupted);
  EXPECT_GT(results[0].seeds_tried, 0);
  // The budget plus generous scheduling slack (shared 2-core CI machines); an
  // unbounded search of 1e8 seeds would take hours.
  EXPECT_LT(seconds, 0.05 + 2.0);
}

// Same random seed → bitwise identical results for 1, 2 and 4 threads, with
// early exit (enough_solutions), several waves and unreachable goals mixed in.
TEST_F(FrankaIk, DeterministicAcrossThreadCounts) {
  std::vector<Eigen::Isometry3d> targets = Targets(120, 31);
  for (int i = 0; i < 120; i += 10) targets[i].translation() *= 4.0;  // unreachable ones
  IkOptions options;
  options.num_seeds = 24;
  options.seeds_per_wave = 4;
  options.enough_solutions = 3;
  options.random_seed = 1234;
  std::vector<std::vector<IkResult>> runs;
  for (int threads : {1, 2, 4}) {
    options.num_threads = threads;
    ASSERT_OK_AND_ASSIGN(std::vector<IkResult> r, SolveIk(franka_.model, Goals(targets), options));
    runs.push_back(std::move(r));
  }
  int solved = 0;
  for (size_t run = 1; run < runs.size(); ++run) {
    for (size_t g = 0; g < targets.size(); ++g) {
      const IkResult& a = runs[0][g];
      const IkResult& b = runs[run][g];
      ASSERT_EQ(a.outcome, b.outcome) << "goal " << g;
      EXPECT_EQ(a.seeds_tried, b.seeds_tried);
      EXPECT_EQ(a.num_converged, b.num_converged);
      EXPECT_EQ(a.num_unique, b.num_unique);
      ASSERT_EQ(a.solutions.size(), b.solutions.size()) << "goal " << g;
      for (size_t k = 0; k < a.solutions.size(); ++k) {
        EXPECT_TRUE(a.solutions[k].q == b.solutions[k].q)
            << "goal " << g << " solution " << k;  // bitwise
        EXPECT_EQ(a.solutions[k].seed_index, b.solutions[k].seed_index);
        EXPECT_EQ(a.solutions[k].iterations, b.solutions[k].iterations);
        EXPECT_EQ(a.solutions[k].position_error, b.solutions[k].position_error);
        EXPECT_EQ(a.solutions[k].rotation_error, b.solutions[k].rotation_error);
      }
      if (run == 1 && a.outcome == IkOutcome::kSuccess) ++solved;
    }
  }
  EXPECT_GE(solved, 100);
  // A different random seed gives different solutions.
  options.random_seed = 99;
  ASSERT_OK_AND_ASSIGN(const std::vector<IkResult> other,
                       SolveIk(franka_.model, Goals(targets), options));
  int differ = 0;
  for (size_t g = 0; g < targets.size(); ++g) {
    if (!other[g].solutions.empty() && !runs[0][g].solutions.empty() &&
        !(other[g].solutions[0].q == runs[0][g].solutions[0].q)) {
      ++differ;
    }
  }
  EXPECT_GT(differ, 50);
}

TEST_F(FrankaIk, CancelFlagStopsWithinMilliseconds) {
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(0.0, 3.0, 0.0);
  std::vector<IkGoal> goals(8);
  for (IkGoal& g : goals)
    g.poses.push_back(PoseTarget{franka_.hand, Eigen::Isometry3d::Identity(), far, kFullPose});
  IkOptions options;
  options.num_seeds = 100000000;
  options.num_threads = 2;
  std::atomic<bool> cancel_flag{false};
  StopCondition cancel;
  cancel.flag = &cancel_flag;
  Clock::time_point cancelled_at;
  std::thread canceller([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    cancelled_at = Clock::now();
    cancel_flag.store(true);
  });
  ASSERT_OK_AND_ASSIGN(const std::vector<IkResult> results,
                       SolveIk(franka_.model, goals, options, cancel));
  const double after = std::chrono::duration<double>(Clock::now() - cancelled_at).count();
  canceller.join();
  for (const IkResult& r : results) {
    EXPECT_EQ(r.outcome, IkOutcome::kCancelled);
    EXPECT_TRUE(r.interrupted);
  }
  EXPECT_LT(after, 1.0) << "returned " << after << " s after the flag was set";
  std::cout << "[ info ] returned " << after * 1e3 << " ms after cancellation\n";
}

TEST_F(FrankaIk, CancelCallbackAndDeadline) {
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(0.0, 0.0, 3.0);
  std::vector<IkGoal> goals(1);
  goals[0].poses.push_back(PoseTarget{franka_.hand, Eigen::Isometry3d::Identity(), far, kFullPose});
  IkOptions options;
  options.num_seeds = 100000000;
  {
    const Clock::time_point stop_at = Clock::now() + std::chrono::milliseconds(40);
    StopCondition cancel;
    cancel.callback = [stop_at] { return Clock::now() >= stop_at; };
    ASSERT_OK_AND_ASSIGN(const std::vector<IkResult> results,
                         SolveIk(franka_.model, goals, options, cancel));
    EXPECT_EQ(results[0].outcome, IkOutcome::kCancelled);
    EXPECT_LT(std::chrono::duration<double>(Clock::now() - stop_at).count(), 1.0);
  }
  {
    StopCondition cancel;
    cancel.deadline = Clock::now() + std::chrono::milliseconds(40);
    ASSERT_OK_AND_ASSIGN(const std::vector<IkResult> results,
                         SolveIk(franka_.model, goals, options, cancel));
    EXPECT_EQ(results[0].outcome, IkOutcome::kTimedOut);
    EXPECT_LT(std::chrono::duration<double>(Clock::now() - *cancel.deadline).count(), 1.0);
  }
}

TEST_F(FrankaIk, GivenSeedIsTriedFirst) {
  std::mt19937 rng(4);
  const Eigen::VectorXd q = RandomConfiguration(franka_.model, rng);
  IkGoal goal;
  goal.poses.push_back(
      PoseTarget{franka_.hand, Eigen::Isometry3d::Identity(), franka_.KdlPose(q), kFullPose});
  goal.seeds = q;
  ASSERT_OK_AND_ASSIGN(const std::vector<IkResult> results,
                       SolveIk(franka_.model, std::vector<IkGoal>{goal}, IkOptions{}));
  ASSERT_EQ(results[0].outcome, IkOutcome::kSuccess);
  EXPECT_EQ(results[0].solutions[0].seed_index, 0);
  EXPECT_EQ(results[0].solutions[0].iterations, 0);
  EXPECT_TRUE(results[0].solutions[0].q.isApprox(q, 1e-12));
}

// Position-only goals have a 4-D solution set: many unique solutions,
// clustered into at most K that stay pairwise farther apart than the
// uniqueness threshold, each still within tolerance.
TEST_F(FrankaIk, ClusteringReturnsAtMostKDiverseSolutions) {
  const std::vector<Eigen::Isometry3d> targets = Targets(5, 8);
  IkOptions options;
  options.num_seeds = 200;
  options.enough_solutions = 0;  // run every seed
  options.max_clusters = 6;
  options.unique_distance = 0.1;
  const JointMetric metric = JointMetric::ForModel(franka_.model);
  ASSERT_OK_AND_ASSIGN(const std::vector<IkResult> results,
                       SolveIk(franka_.model, Goals(targets, kPositionOnly), options));
  for (size_t t = 0; t < targets.size(); ++t) {
    const IkResult& r = results[t];
    ASSERT_EQ(r.outcome, IkOutcome::kSuccess);
    EXPECT_EQ(r.seeds_tried, 200);
    EXPECT_GT(r.num_unique, options.max_clusters);
    ASSERT_LE(static_cast<int>(r.solutions.size()), options.max_clusters);
    EXPECT_GE(static_cast<int>(r.solutions.size()), options.max_clusters - 1);
    int members = 0;
    for (size_t a = 0; a < r.solutions.size(); ++a) {
      members += r.solutions[a].cluster_size;
      EXPECT_LE(PositionError(franka_.KdlPose(r.solutions[a].q), targets[t]),
                options.tolerance.position);
      for (size_t b = 0; b < a; ++b) {
        EXPECT_GT(metric.Distance(r.solutions[a].q, r.solutions[b].q), options.unique_distance);
      }
      if (a > 0) {
        EXPECT_LT(r.solutions[a - 1].seed_index, r.solutions[a].seed_index);
      }
    }
    EXPECT_EQ(members, r.num_unique);
  }
}

// The null-space pull brings solutions of a redundant goal closer to the
// retract configuration without costing success.
TEST_F(FrankaIk, RetractPullBiasesRedundantSolutions) {
  const std::vector<Eigen::Isometry3d> targets = Targets(100, 13);
  Eigen::VectorXd retract(7);
  retract << 0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785;
  const JointMetric metric = JointMetric::ForModel(franka_.model);
  auto mean_distance = [&](double gain, int* solved) {
    IkOptions options;
    options.retract_config = retract;
    options.retract_gain = gain;
    auto results = SolveIk(franka_.model, Goals(targets, kPositionOnly), options);
    EXPECT_TRUE(results.ok());
    double sum = 0.0;
    *solved = 0;
    for (const IkResult& r : *results) {
      if (r.outcome != IkOutcome::kSuccess) continue;
      ++*solved;
      sum += metric.Distance(r.solutions[0].q, retract);
    }
    return sum / std::max(1, *solved);
  };
  int solved_off = 0, solved_on = 0;
  const double off = mean_distance(0.0, &solved_off);
  const double on = mean_distance(0.5, &solved_on);
  EXPECT_EQ(solved_off, 100);
  EXPECT_GE(solved_on, 99);
  EXPECT_LT(on, 0.8 * off) << "with pull " << on << ", without " << off;
}

}  // namespace
}  // namespace automoma
