// Collision-aware IK (engine/tasks/collision_ik.h) on the Franka at a
// cluttered table (tests/ik/cluttered_table.h). The reference for "collision
// free" is an FCL ExactChecker built here from the URDF tree and the world
// with the test's own mask (adjacent links + cuRobo's ignore list), and FK
// of the returned joints reaches the target.

#include "engine/tasks/collision_ik.h"

#include <gtest/gtest.h>

#include <gmock/gmock.h>

#include <cstdio>
#include <random>

#include "engine/collision/sphere_model.h"
#include "engine/sdf/esdf.h"
#include "tests/common/assets.h"
#include "tests/common/status_matchers.h"
#include "tests/ik/cluttered_table.h"

namespace automoma::tasks {
namespace {

using automoma::testing::AssembleFranka;
using automoma::testing::ClutteredTable;

class IkCollisionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    SKIP_WITHOUT_SHARED_ASSETS();
    const std::string assets = automoma::testing::SharedAssetsDir().string();
    ASSERT_OK_AND_ASSIGN(robot_, AssembleFranka(assets));
    world_ = ClutteredTable();
    ASSERT_OK_AND_ASSIGN(
        sdf::Esdf esdf,
        sdf::BuildEsdf(world_.ToEsdfShapes(), automoma::testing::ClutteredTableMin(),
                       automoma::testing::ClutteredTableMax(), 0.02));
    esdf_ = std::make_shared<const sdf::Esdf>(std::move(esdf));
    ASSERT_OK_AND_ASSIGN(spheres_, collision::ReadCuroboSphereConfig(
                                       assets + "/franka_panda_curobo/franka_curobo_v2.yml"));
    ASSERT_OK_AND_ASSIGN(
        collision_, BuildIkCollisionModel(robot_.tree, robot_.model, &spheres_, &world_, esdf_));

    // The test's own checker.
    collision::LinkPairMask mask = collision::AdjacentLinkMask(robot_.model);
    collision::IgnoreNamedPairs(robot_.model, spheres_.self_collision_ignore,
                                collision::IgnoreReason::kConfig, mask);
    ASSERT_OK_AND_ASSIGN(collision::ExactChecker checker,
                         collision::ExactChecker::Create(robot_.tree, robot_.model, world_, &mask));
    reference_ = std::make_unique<collision::ExactChecker>(std::move(checker));
    targets_ = ClutterTargets(12, 7);
    ASSERT_EQ(targets_.size(), 12u);
  }

  // Hand poses of random collision-free configurations (reference check)
  // with the hand among the objects on the table (x 0.35–0.95 m, |y| ≤ 0.5,
  // z 0.22–0.6 m): reachable, with at least one free solution.
  std::vector<Eigen::Isometry3d> ClutterTargets(int count, unsigned seed) {
    std::mt19937 rng(seed);
    Data data(robot_.model);
    std::vector<Eigen::Isometry3d> out;
    for (int tries = 0; tries < 200000 && static_cast<int>(out.size()) < count; ++tries) {
      Eigen::VectorXd q(robot_.model.num_dofs);
      for (int d = 0; d < q.size(); ++d) {
        q[d] = std::uniform_real_distribution<double>(robot_.model.lower[d],
                                                      robot_.model.upper[d])(rng);
      }
      ForwardKinematics(robot_.model, data, q);
      const Eigen::Vector3d p = data.X_WL[robot_.end_effector].translation();
      if (p.x() < 0.35 || p.x() > 0.95 || std::abs(p.y()) > 0.5 || p.z() < 0.22 || p.z() > 0.6)
        continue;
      if (reference_->Check(q, data).in_collision) continue;
      out.push_back(data.X_WL[robot_.end_effector]);
    }
    return out;
  }

  std::vector<IkGoal> Goals() const {
    std::vector<IkGoal> goals(targets_.size());
    for (size_t g = 0; g < targets_.size(); ++g) {
      goals[g].poses.push_back(
          {robot_.end_effector, Eigen::Isometry3d::Identity(), targets_[g], kFullPose});
    }
    return goals;
  }

  IkOptions Options() const {
    IkOptions o;
    o.num_seeds = 64;
    o.enough_solutions = 4;
    o.random_seed = 3;
    o.joint_weights = robot_.joint_weights;
    return o;
  }

  bool ReferenceCollides(const Eigen::VectorXd& q) {
    Data data(robot_.model);
    return reference_->Check(q, data).in_collision;
  }

  void ExpectReaches(const Eigen::VectorXd& q, const Eigen::Isometry3d& target) {
    Data data(robot_.model);
    ForwardKinematics(robot_.model, data, q);
    const Eigen::Isometry3d& X = data.X_WL[robot_.end_effector];
    EXPECT_LT((X.translation() - target.translation()).norm(), 5e-3);
    EXPECT_LT(Eigen::AngleAxisd(target.linear().transpose() * X.linear()).angle(), 0.05);
    for (int d = 0; d < q.size(); ++d) {
      EXPECT_GE(q[d], robot_.model.lower[d] - 1e-9);
      EXPECT_LE(q[d], robot_.model.upper[d] + 1e-9);
    }
  }

  RobotDescription robot_;
  collision::CollisionWorld world_;
  std::shared_ptr<const sdf::Esdf> esdf_;
  collision::SphereConfig spheres_;
  IkCollisionModel collision_;
  std::unique_ptr<collision::ExactChecker> reference_;
  std::vector<Eigen::Isometry3d> targets_;
};

TEST_F(IkCollisionTest, EveryReturnedSolutionIsCollisionFreeAndPlainIkCollides) {
  ASSERT_EQ(collision_.costs.size(), 2u);  // world + self
  const std::vector<IkGoal> goals = Goals();
  // Both round orders; filter-first solves every goal costs-first solves
  // (its second round is costs-first's first, on the same seeds).
  std::vector<bool> solved_by_costs_first;
  int solved = 0;
  for (const CollisionIkOrder order :
       {CollisionIkOrder::kCostsFirst, CollisionIkOrder::kFilterFirst}) {
    SCOPED_TRACE(order == CollisionIkOrder::kCostsFirst ? "costs first" : "filter first");
    ASSERT_OK_AND_ASSIGN(const std::vector<IkResult> results,
                         SolveCollisionFreeIk(robot_.model, nullptr, collision_, goals, Options(),
                                              {}, {.order = order}));
    ASSERT_EQ(results.size(), goals.size());
    solved = 0;
    for (size_t g = 0; g < results.size(); ++g) {
      SCOPED_TRACE(g);
      const bool ok = results[g].outcome == IkOutcome::kSuccess;
      if (order == CollisionIkOrder::kCostsFirst) {
        solved_by_costs_first.push_back(ok);
      } else if (solved_by_costs_first[g]) {
        EXPECT_TRUE(ok) << "costs-first solved this goal: " << results[g].message;
      }
      if (!ok) {
        EXPECT_EQ(results[g].outcome, IkOutcome::kIkFail);
        continue;
      }
      ++solved;
      EXPECT_FALSE(results[g].solutions.empty());
      for (const IkSolution& s : results[g].solutions) {
        EXPECT_FALSE(ReferenceCollides(s.q)) << s.q.transpose();
        ExpectReaches(s.q, targets_[g]);
      }
    }
    EXPECT_GE(solved, 11) << "of 12 targets with a known free solution";
  }

  // Without collision checking the same targets give colliding solutions
  // (every unique solution of every seed is kept).
  IkOptions plain = Options();
  plain.enough_solutions = 0;
  ASSERT_OK_AND_ASSIGN(const std::vector<IkResult> unchecked, SolveIk(robot_.model, goals, plain));
  int colliding = 0, total = 0;
  for (const IkResult& r : unchecked) {
    for (const IkSolution& s : r.solutions) {
      ++total;
      colliding += ReferenceCollides(s.q);
    }
  }
  std::printf("collision-aware: %d/12 solved; plain IK: %d of %d unique solutions collide\n",
              solved, colliding, total);
  EXPECT_GT(colliding, total / 10) << colliding << " of " << total;
}

TEST_F(IkCollisionTest, AllCollidingSolutionsEndIkFailWithAMessage) {
  // No costs: IK converges freely, and the exact filter must drop what
  // collides. A target with the hand inside box_flat: every solution
  // collides.
  IkCollisionModel filter_only = collision_;
  filter_only.costs.clear();
  std::vector<IkGoal> goals = Goals();
  IkGoal inside;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(3.14159265358979, Eigen::Vector3d::UnitX())
                   .toRotationMatrix();  // pointing down
  X.translation() = Eigen::Vector3d(0.6, -0.25, 0.26);
  inside.poses.push_back({robot_.end_effector, Eigen::Isometry3d::Identity(), X, kFullPose});
  goals.push_back(inside);
  ASSERT_OK_AND_ASSIGN(const std::vector<IkResult> plain, SolveIk(robot_.model, goals, Options()));
  ASSERT_EQ(plain.back().outcome, IkOutcome::kSuccess);  // reachable, just inside a box
  ASSERT_OK_AND_ASSIGN(const std::vector<IkResult> results,
                       SolveCollisionFreeIk(robot_.model, nullptr, filter_only, goals, Options()));
  EXPECT_EQ(results.back().outcome, IkOutcome::kIkFail);
  EXPECT_TRUE(results.back().solutions.empty());
  std::printf("message: %s\n", results.back().message.c_str());
  EXPECT_NE(results.back().message.find("IK solutions collide"), std::string::npos)
      << results.back().message;
  EXPECT_NE(results.back().message.find("vs world"), std::string::npos) << results.back().message;
  for (size_t g = 0; g + 1 < results.size(); ++g) {
    for (const IkSolution& s : results[g].solutions) EXPECT_FALSE(ReferenceCollides(s.q));
  }
}

TEST_F(IkCollisionTest, DeterministicForAnyThreadCountAndClustered) {
  const std::vector<IkGoal> goals = Goals();
  IkOptions o = Options();
  o.enough_solutions = 6;
  o.max_clusters = 2;
  ASSERT_OK_AND_ASSIGN(const std::vector<IkResult> one,
                       SolveCollisionFreeIk(robot_.model, nullptr, collision_, goals, o));
  o.num_threads = 2;
  ASSERT_OK_AND_ASSIGN(const std::vector<IkResult> two,
                       SolveCollisionFreeIk(robot_.model, nullptr, collision_, goals, o));
  ASSERT_EQ(one.size(), two.size());
  for (size_t g = 0; g < one.size(); ++g) {
    EXPECT_EQ(one[g].outcome, two[g].outcome);
    EXPECT_LE(one[g].solutions.size(), 2u);
    ASSERT_EQ(one[g].solutions.size(), two[g].solutions.size());
    for (size_t k = 0; k < one[g].solutions.size(); ++k) {
      EXPECT_EQ(one[g].solutions[k].q, two[g].solutions[k].q);
      EXPECT_FALSE(ReferenceCollides(one[g].solutions[k].q));
    }
  }
}

TEST_F(IkCollisionTest, SelfOnlyModelChecksNoWorld) {
  ASSERT_OK_AND_ASSIGN(
      const IkCollisionModel self_only,
      BuildIkCollisionModel(robot_.tree, robot_.model, &spheres_, nullptr, nullptr));
  EXPECT_EQ(self_only.costs.size(), 1u);
  EXPECT_EQ(self_only.world_checker, nullptr);
  ASSERT_NE(self_only.self_checker, nullptr);
  ASSERT_OK_AND_ASSIGN(const std::vector<IkResult> results,
                       SolveCollisionFreeIk(robot_.model, nullptr, self_only, Goals(), Options()));
  Data data(robot_.model);
  for (size_t g = 0; g < results.size(); ++g) {
    for (const IkSolution& s : results[g].solutions) {
      EXPECT_FALSE(reference_->CheckSelf(s.q, data).in_collision);
      ExpectReaches(s.q, targets_[g]);
    }
  }
  IkCollisionModelOptions bad;
  bad.ik_collision_rows = 0;
  EXPECT_THAT(BuildIkCollisionModel(robot_.tree, robot_.model, &spheres_, nullptr, nullptr, bad),
              automoma::testing::StatusIs(absl::StatusCode::kInvalidArgument,
                                          ::testing::HasSubstr("ik_collision_rows")));
}

TEST_F(IkCollisionTest, ExactCheckAgreesWithTheReferenceOnWorldAndSelfContacts) {
  // Random configurations: CollidesExactly (one checker serving world and
  // self) must agree with the reference on each kind of contact.
  std::mt19937 rng(13);
  Data data(robot_.model);
  int self_only = 0, world = 0, free = 0;
  for (int k = 0; k < 400; ++k) {
    Eigen::VectorXd q(robot_.model.num_dofs);
    for (int d = 0; d < q.size(); ++d) {
      q[d] =
          std::uniform_real_distribution<double>(robot_.model.lower[d], robot_.model.upper[d])(rng);
    }
    const bool w = reference_->CheckWorld(q, data).in_collision;
    const bool s = reference_->CheckSelf(q, data).in_collision;
    std::string why;
    const bool ours = CollidesExactly(collision_, q, data, &why);
    if (s && !w) {
      ++self_only;
      EXPECT_TRUE(ours) << q.transpose();
      EXPECT_NE(why.find("vs link"), std::string::npos) << why;
    } else if (w) {
      ++world;
      EXPECT_TRUE(ours);
      EXPECT_NE(why.find("vs world"), std::string::npos) << why;
    } else {
      ++free;
      EXPECT_FALSE(ours) << why;
    }
  }
  EXPECT_GT(self_only, 0);
  EXPECT_GT(world, 0);
  EXPECT_GT(free, 0);
}

}  // namespace
}  // namespace automoma::tasks
