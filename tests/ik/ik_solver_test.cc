// IK solver internals and contracts on the project's own robot
// (configs/robots/summit_franka.yaml, always present): residual Jacobians
// of every goal form against central finite differences, option and goal
// validation by message text, fixed DoFs, extra cost terms (a half-space
// constraint in residual and in scalar form), and no heap allocation in the
// per-seed kernel.

#include "engine/ik/ik_solver_internal.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <random>

#include "engine/ik/ik.h"
#include "engine/ik/ik_cost.h"
#include "engine/kinematics/robot.h"
#include "engine/objects/object_config.h"
#include "engine/vkc/chain_constraint.h"
#include "tests/common/assets.h"
#include "tests/common/status_matchers.h"
#include "tests/ik/ik_test_util.h"
#include "tests/common/malloc_counter.h"  // this binary counts malloc calls

namespace automoma {
namespace {

using ::automoma::testing::IsOk;
using ::automoma::testing::RandomConfiguration;
using ::automoma::testing::RandomRotation;
using ::automoma::testing::StatusIs;
using ::testing::HasSubstr;

const RobotDescription& SummitFranka() {
  static const RobotDescription* robot = [] {
    auto r = LoadRobotConfig(::automoma::testing::ProjectFile("configs/robots/summit_franka.yaml"));
    EXPECT_TRUE(r.ok()) << r.status();
    return new RobotDescription(*std::move(r));
  }();
  return *robot;
}

Eigen::Isometry3d RandomOffset(std::mt19937& rng, double translation) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = RandomRotation(rng);
  X.translation() = translation * ::automoma::testing::RandomUnitVector(rng);
  return X;
}

// max |J − J_fd| of the goal residual at x, J_fd by central differences.
double JacobianError(const ik_internal::Context& ctx, const ik_internal::CompiledGoal& goal,
                     const Eigen::VectorXd& x) {
  ik_internal::Workspace ws(ctx, goal.num_rows);
  const int m = goal.num_rows, n = ctx.model->num_dofs;
  Eigen::VectorXd r(m), rp(m), rm(m);
  ik_internal::Evaluate(ctx, goal, ws, x, r, true);
  const Eigen::MatrixXd J = ws.J.topRows(m);
  Eigen::MatrixXd J_fd(m, n);
  const double h = 1e-6;
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd xp = x, xm = x;
    xp[i] += h;
    xm[i] -= h;
    ik_internal::Evaluate(ctx, goal, ws, xp, rp, false);
    ik_internal::Evaluate(ctx, goal, ws, xm, rm, false);
    J_fd.col(i) = (rp - rm) / (2 * h);
  }
  // The residual-only evaluation agrees with the one that fills J.
  ik_internal::Evaluate(ctx, goal, ws, x, rp, false);
  EXPECT_EQ(r, rp);
  return (J - J_fd).cwiseAbs().maxCoeff();
}

struct MaskCase {
  const char* name;
  PoseMask mask;
};

class ResidualJacobian : public ::testing::TestWithParam<MaskCase> {};

TEST_P(ResidualJacobian, MatchesCentralDifferences) {
  const RobotDescription& robot = SummitFranka();
  const Model& model = robot.model;
  std::mt19937 rng(42);
  IkOptions options;
  options.orientation_weight = 0.3;
  const ik_internal::Context ctx = ik_internal::MakeContext(model, nullptr, options);
  Data data(model);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q_target = RandomConfiguration(model, rng);
    ForwardKinematics(model, data, q_target);
    IkGoal goal;
    const Eigen::Isometry3d X_LT = RandomOffset(rng, 0.1);
    goal.poses.push_back(PoseTarget{robot.end_effector, X_LT, data.X_WL[robot.end_effector] * X_LT,
                                    GetParam().mask});
    // A second target on another link, always full.
    const int elbow = model.LinkIndex("panda_link4");
    goal.poses.push_back(
        PoseTarget{elbow, Eigen::Isometry3d::Identity(), data.X_WL[elbow], kFullPose});
    ASSERT_OK_AND_ASSIGN(const ik_internal::CompiledGoal compiled,
                         ik_internal::CompileGoal(ctx, goal));
    // Off the target by up to ~0.5 rad per joint (rotation errors stay < π).
    Eigen::VectorXd x = q_target;
    for (int d = 0; d < x.size(); ++d)
      x[d] += std::uniform_real_distribution<double>(-0.25, 0.25)(rng);
    EXPECT_LT(JacobianError(ctx, compiled, x), 2e-7) << GetParam().name << " trial " << trial;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Masks, ResidualJacobian,
    ::testing::Values(MaskCase{"full", kFullPose}, MaskCase{"position_only", kPositionOnly},
                      MaskCase{"free_x", FreeRotationAbout(0)},
                      MaskCase{"free_y", FreeRotationAbout(1)},
                      MaskCase{"free_yaw", FreeRotationAbout(2)},
                      MaskCase{"slide_x", PoseMask{false, true, true, true, true, true}},
                      MaskCase{"xz_only", PoseMask{true, false, true, false, false, false}}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(ResidualJacobianCosts, HalfSpaceAndScalarCostsMatchCentralDifferences) {
  const RobotDescription& robot = SummitFranka();
  const Model& model = robot.model;
  const int elbow = model.LinkIndex("panda_link4");
  IkOptions options;
  // Always violated (a plane far above), so the hinge is in its smooth part.
  options.costs.push_back(std::make_shared<HalfSpaceCost>(
      elbow, Eigen::Vector3d(0.01, 0.02, 0.03), Eigen::Vector3d(0.1, -0.2, 1.0), 5.0, 2.0));
  options.costs.push_back(MakeScalarCostTerm(
      "quadratic_bowl", [](const Model& m, const Data&, const Eigen::Ref<const Eigen::VectorXd>& x,
                           Eigen::Ref<Eigen::VectorXd> grad) {
        const double c = 0.5 * x.squaredNorm() + 1.0;
        if (grad.size() == m.num_dofs) grad = x;
        return c;
      }));
  const ik_internal::Context ctx = ik_internal::MakeContext(model, nullptr, options);
  std::mt19937 rng(3);
  Data data(model);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd x = RandomConfiguration(model, rng);
    ForwardKinematics(model, data, x);
    IkGoal goal;
    goal.poses.push_back(PoseTarget{robot.end_effector, Eigen::Isometry3d::Identity(),
                                    data.X_WL[robot.end_effector], kPositionOnly});
    ASSERT_OK_AND_ASSIGN(const ik_internal::CompiledGoal compiled,
                         ik_internal::CompileGoal(ctx, goal));
    EXPECT_EQ(compiled.num_rows, 3 + 1 + 1);
    EXPECT_LT(JacobianError(ctx, compiled, x), 2e-7) << "trial " << trial;
  }
}

// ---- Validation.

struct BadOptionsCase {
  const char* name;
  std::function<void(IkOptions&)> edit;
  const char* message;
};

class BadOptions : public ::testing::TestWithParam<BadOptionsCase> {};

TEST_P(BadOptions, AreInvalidArgumentWithTheFieldName) {
  IkOptions options;
  GetParam().edit(options);
  EXPECT_THAT(ValidateIkOptions(SummitFranka().model, options),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr(GetParam().message)));
  IkGoal goal;
  goal.poses.push_back(PoseTarget{SummitFranka().end_effector, {}, {}, kPositionOnly});
  EXPECT_THAT(SolveIk(SummitFranka().model, std::vector<IkGoal>{goal}, options),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr(GetParam().message)));
}

INSTANTIATE_TEST_SUITE_P(
    Fields, BadOptions,
    ::testing::Values(
        BadOptionsCase{"tolerance", [](IkOptions& o) { o.tolerance.position = 0.0; },
                       "IkOptions.tolerance.position must be positive"},
        BadOptionsCase{"rotation_nan", [](IkOptions& o) { o.tolerance.rotation = NAN; },
                       "tolerance.rotation"},
        BadOptionsCase{"seeds", [](IkOptions& o) { o.num_seeds = 0; },
                       "IkOptions.num_seeds must be >= 1, got 0"},
        BadOptionsCase{"wave", [](IkOptions& o) { o.seeds_per_wave = 0; }, "seeds_per_wave"},
        BadOptionsCase{"enough", [](IkOptions& o) { o.enough_solutions = -1; }, "enough_solutions"},
        BadOptionsCase{"iterations", [](IkOptions& o) { o.max_iterations = 0; }, "max_iterations"},
        BadOptionsCase{"budget", [](IkOptions& o) { o.time_budget_s = 0.0; }, "time_budget_s"},
        BadOptionsCase{"threads", [](IkOptions& o) { o.num_threads = -2; }, "num_threads"},
        BadOptionsCase{"weights_size",
                       [](IkOptions& o) { o.joint_weights = Eigen::VectorXd::Ones(3); },
                       "joint_weights has size 3; the model has 10 DoFs"},
        BadOptionsCase{"weights_sign",
                       [](IkOptions& o) {
                         o.joint_weights = Eigen::VectorXd::Ones(10);
                         o.joint_weights[4] = -1.0;
                       },
                       "joint_weights[4] ('panda_joint2') must be positive"},
        BadOptionsCase{"retract_size",
                       [](IkOptions& o) { o.retract_config = Eigen::VectorXd::Zero(2); },
                       "retract_config has size 2"},
        BadOptionsCase{"retract_gain", [](IkOptions& o) { o.retract_gain = 2.0; },
                       "retract_gain must be in [0, 1]"},
        BadOptionsCase{"orientation_weight", [](IkOptions& o) { o.orientation_weight = -1.0; },
                       "orientation_weight"},
        BadOptionsCase{"damping", [](IkOptions& o) { o.initial_damping = 0.0; }, "initial_damping"},
        BadOptionsCase{"convergence", [](IkOptions& o) { o.convergence_fraction = 1.5; },
                       "convergence_fraction"},
        BadOptionsCase{"stall", [](IkOptions& o) { o.stall_iterations = 0; }, "stall_iterations"},
        BadOptionsCase{"unique", [](IkOptions& o) { o.unique_distance = -1.0; }, "unique_distance"},
        BadOptionsCase{"clusters", [](IkOptions& o) { o.max_clusters = -1; }, "max_clusters"},
        BadOptionsCase{"null_cost", [](IkOptions& o) { o.costs.push_back(nullptr); },
                       "IkOptions.costs[0] is null"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(IkGoals, MalformedGoalsAreInvalidOneByOne) {
  const RobotDescription& robot = SummitFranka();
  const Model& model = robot.model;
  Data data(model);
  ForwardKinematics(model, data, robot.retract_config);
  const PoseTarget good{robot.end_effector, Eigen::Isometry3d::Identity(),
                        data.X_WL[robot.end_effector], kFullPose};
  std::vector<IkGoal> goals(8);
  goals[0].poses = {good};
  goals[1].poses = {good};
  goals[1].poses[0].link = model.num_links;
  goals[2].poses = {good};
  goals[2].poses[0].mask = PoseMask{true, true, true, false, false, true};
  goals[3].poses = {good};
  goals[3].seeds = Eigen::MatrixXd::Zero(4, 2);
  goals[4].poses = {good};
  goals[4].fixed_dofs = {{model.DofIndex("panda_joint4"), 1.0}};  // limit is [-3.07, -0.07]
  // goals[5]: no target.
  goals[6].poses = {good};
  goals[6].poses[0].X_WT.translation().x() = NAN;
  goals[7].poses = {good};
  goals[7].poses[0].mask = PoseMask{false, false, false, false, false, false};
  ASSERT_OK_AND_ASSIGN(const std::vector<IkResult> results, SolveIk(model, goals, IkOptions{}));
  EXPECT_EQ(results[0].outcome, IkOutcome::kSuccess);
  const char* expected[] = {"",
                            "pose target 0: link index 35 is out of range [0, 35)",
                            "pose target 0: mask constrains exactly one rotation axis",
                            "seeds have 4 rows; the model has 10 DoFs",
                            "fixed DoF 'panda_joint4': value 1 is outside its limits",
                            "goal has no pose target",
                            "pose target 0: non-finite pose",
                            "pose target 0: mask constrains nothing"};
  for (int g = 1; g < 8; ++g) {
    EXPECT_EQ(results[g].outcome, IkOutcome::kInvalid) << g;
    EXPECT_THAT(results[g].message,
                HasSubstr(g == 1 ? absl::StrCat("link index ", model.num_links) : expected[g]))
        << g;
  }
  EXPECT_EQ(IkOutcomeName(IkOutcome::kInvalid), "INVALID");
  EXPECT_EQ(IkOutcomeName(IkOutcome::kIkFail), "IK_FAIL");
}

TEST(IkGoals, FixedDofsAreHeldExactly) {
  const RobotDescription& robot = SummitFranka();
  const Model& model = robot.model;
  Data data(model);
  std::mt19937 rng(5);
  Eigen::VectorXd q = RandomConfiguration(model, rng);
  q.head<3>() << 0.3, -0.2, 0.4;
  ForwardKinematics(model, data, q);
  IkGoal goal;
  goal.poses.push_back(PoseTarget{robot.end_effector, Eigen::Isometry3d::Identity(),
                                  data.X_WL[robot.end_effector], kFullPose});
  goal.fixed_dofs = {{0, 0.3}, {1, -0.2}, {2, 0.4}};
  IkOptions options;
  options.enough_solutions = 4;
  ASSERT_OK_AND_ASSIGN(const std::vector<IkResult> results,
                       SolveIk(model, std::vector<IkGoal>{goal}, options));
  ASSERT_EQ(results[0].outcome, IkOutcome::kSuccess);
  for (const IkSolution& s : results[0].solutions) {
    EXPECT_EQ(s.q[0], 0.3);
    EXPECT_EQ(s.q[1], -0.2);
    EXPECT_EQ(s.q[2], 0.4);
  }
}

// ---- Extra costs: keep the elbow above a plane.

class HalfSpace : public ::testing::Test {
 protected:
  void SetUp() override {
    const RobotDescription& robot = SummitFranka();
    elbow_ = robot.model.LinkIndex("panda_link4");
    // Base fixed at the origin; a TCP position low in front of the robot.
    target_ = Eigen::Isometry3d::Identity();
    target_.translation() = Eigen::Vector3d(0.7, 0.0, 0.35);
    goal_.poses.push_back(
        PoseTarget{robot.end_effector, Eigen::Isometry3d::Identity(), target_, kPositionOnly});
    goal_.fixed_dofs = {{0, 0.0}, {1, 0.0}, {2, 0.0}};
    options_.num_seeds = 200;
    options_.enough_solutions = 0;
    options_.unique_distance = 0.05;
  }

  // Elbow heights of the solutions, by an independent tree walk.
  std::vector<double> ElbowHeights(const IkResult& r) const {
    const RobotDescription& robot = SummitFranka();
    std::vector<double> z;
    Data data(robot.model);
    for (const IkSolution& s : r.solutions) {
      ForwardKinematics(robot.model, data, s.q);
      z.push_back(data.X_WL[elbow_].translation().z());
      EXPECT_LE((data.X_WL[robot.end_effector].translation() - target_.translation()).norm(), 5e-3);
    }
    return z;
  }

  int elbow_ = -1;
  Eigen::Isometry3d target_;
  IkGoal goal_;
  IkOptions options_;
};

TEST_F(HalfSpace, ResidualFormKeepsTheElbowAbovePlane) {
  const Model& model = SummitFranka().model;
  ASSERT_OK_AND_ASSIGN(const std::vector<IkResult> free,
                       SolveIk(model, std::vector<IkGoal>{goal_}, options_));
  ASSERT_EQ(free[0].outcome, IkOutcome::kSuccess);
  const std::vector<double> z_free = ElbowHeights(free[0]);
  const double c = 0.9;
  const int below = std::count_if(z_free.begin(), z_free.end(), [&](double z) { return z < c; });
  ASSERT_GT(below, 0)
      << "the plane must cut the unconstrained solution set for the test to mean something";
  ASSERT_LT(below, static_cast<int>(z_free.size()));

  options_.costs.push_back(std::make_shared<HalfSpaceCost>(elbow_, Eigen::Vector3d::Zero(),
                                                           Eigen::Vector3d::UnitZ(), c,
                                                           /*weight=*/1.0, /*tolerance=*/1e-4));
  ASSERT_OK_AND_ASSIGN(const std::vector<IkResult> held,
                       SolveIk(model, std::vector<IkGoal>{goal_}, options_));
  ASSERT_EQ(held[0].outcome, IkOutcome::kSuccess);
  for (double z : ElbowHeights(held[0])) EXPECT_GE(z, c - 1e-4);
  for (const IkSolution& s : held[0].solutions) EXPECT_LE(s.cost, 0.5 * 1e-8);
}

TEST_F(HalfSpace, ScalarFormKeepsTheElbowAbovePlane) {
  const Model& model = SummitFranka().model;
  const double c = 0.9;
  const int elbow = elbow_;
  // c(x) = ½ max(0, c − z)², ∇c = −max(0, c − z) ∂z/∂x.
  options_.costs.push_back(MakeScalarCostTerm(
      "elbow_above",
      [elbow, c](const Model& m, const Data& data, const Eigen::Ref<const Eigen::VectorXd>&,
                 Eigen::Ref<Eigen::VectorXd> grad) {
        const double v = std::max(0.0, c - data.X_WL[elbow].translation().z());
        if (grad.size() == m.num_dofs) {
          thread_local Matrix6Xd J;
          if (J.cols() != m.num_dofs) J.setZero(6, m.num_dofs);  // once per thread
          PointJacobian(m, data, elbow, Eigen::Vector3d::Zero(), J);
          grad = -v * J.row(2).transpose();
        }
        return 0.5 * v * v;
      },
      /*tolerance=*/1e-4));
  ASSERT_OK_AND_ASSIGN(const std::vector<IkResult> held,
                       SolveIk(model, std::vector<IkGoal>{goal_}, options_));
  ASSERT_EQ(held[0].outcome, IkOutcome::kSuccess);
  for (double z : ElbowHeights(held[0])) EXPECT_GE(z, c - 1e-4);
}

TEST_F(HalfSpace, UnsatisfiableConstraintFails) {
  options_.num_seeds = 16;
  options_.costs.push_back(std::make_shared<HalfSpaceCost>(elbow_, Eigen::Vector3d::Zero(),
                                                           Eigen::Vector3d::UnitZ(), 5.0));
  ASSERT_OK_AND_ASSIGN(const std::vector<IkResult> r,
                       SolveIk(SummitFranka().model, std::vector<IkGoal>{goal_}, options_));
  EXPECT_EQ(r[0].outcome, IkOutcome::kIkFail);
  EXPECT_EQ(r[0].seeds_tried, 16);
}

// ---- No allocation in the per-seed kernel.

TEST(SeedKernel, DoesNotAllocate) {
#if !AUTOMOMA_COUNT_MALLOC
  GTEST_SKIP() << "malloc is owned by the sanitizer";
#else
  const RobotDescription& robot = SummitFranka();
  const Model& model = robot.model;
  IkOptions options;
  options.retract_config = robot.retract_config;
  options.retract_gain = 0.3;
  options.costs.push_back(std::make_shared<HalfSpaceCost>(
      model.LinkIndex("panda_link4"), Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 0.5));
  const ik_internal::Context ctx = ik_internal::MakeContext(model, nullptr, options);
  Data data(model);
  ForwardKinematics(model, data, robot.retract_config);
  IkGoal goal;
  goal.poses.push_back(PoseTarget{robot.end_effector, Eigen::Isometry3d::Identity(),
                                  data.X_WL[robot.end_effector], kFullPose});
  goal.poses.push_back(PoseTarget{model.LinkIndex("panda_link3"), Eigen::Isometry3d::Identity(),
                                  data.X_WL[model.LinkIndex("panda_link3")], FreeRotationAbout(2)});
  ASSERT_OK_AND_ASSIGN(const ik_internal::CompiledGoal compiled,
                       ik_internal::CompileGoal(ctx, goal));
  ik_internal::Workspace ws(ctx, compiled.num_rows);
  std::atomic<int> reason{0};
  const StopCondition never;
  StopPoller stop(never, &reason);
  Eigen::VectorXd x(model.num_dofs);
  int iterations = 0;
  const long before = g_malloc_calls.load();
  for (int s = 0; s < 50; ++s) {
    ik_internal::MakeSeed(ctx, compiled, 0, s, x);
    iterations += ik_internal::SolveSeed(ctx, compiled, ws, x, stop).iterations;
  }
  const long after = g_malloc_calls.load();
  EXPECT_EQ(after - before, 0) << "over " << iterations << " iterations";
  EXPECT_GT(iterations, 100);
#endif
}

}  // namespace
}  // namespace automoma
