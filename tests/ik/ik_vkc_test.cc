// VKC IK on the project's own robot and objects (configs/): summit_franka +
// wall_cabinet (door) and + base_cabinet_drawer (drawer). Goal: object joint
// at φ with the chain closed. Each solution is checked twice: by the VKC's
// ChainResidual, and INDEPENDENTLY by recomposing the chain from the robot's
// own model (not the VKC) and a plain tree walk over the original,
// un-inverted object (tests/vkc/vkc_test_util.h TreeFk):
//   X_WF' = X_W_tcp(q_robot) · X_HE⁻¹ · X_WH(φ)⁻¹ · X_WF(φ)   vs  X_WF*.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>

#include "engine/ik/ik.h"
#include "engine/ik/ik_cluster.h"
#include "engine/kinematics/robot.h"
#include "engine/objects/object_config.h"
#include "engine/vkc/chain_constraint.h"
#include "tests/common/assets.h"
#include "tests/common/status_matchers.h"
#include "tests/common/vkc_tasks.h"
#include "tests/ik/ik_test_util.h"
#include "tests/vkc/vkc_test_util.h"

namespace automoma {
namespace {

using ::automoma::testing::BuildObjectVkc;
using ::automoma::testing::PositionError;
using ::automoma::testing::RotationError;
using ::automoma::testing::StatusIs;
using ::automoma::testing::TreeFk;
using ::testing::HasSubstr;

struct Scene {
  const char* object;
  Eigen::Vector3d p_W_object;  // cabinet root, turned by π about z to face the robot at the origin
};

class VkcIk : public ::testing::TestWithParam<Scene> {
 protected:
  void SetUp() override {
    ASSERT_OK_AND_ASSIGN(
        robot_,
        LoadRobotConfig(::automoma::testing::ProjectFile("configs/robots/summit_franka.yaml")));
    ASSERT_OK_AND_ASSIGN(
        object_, LoadObjectConfig(::automoma::testing::ProjectFile(std::string("configs/objects/") +
                                                                   GetParam().object + ".yaml")));
    X_W_object_ = Eigen::Isometry3d::Identity();
    X_W_object_.translation() = GetParam().p_W_object;
    X_W_object_.linear() =
        Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  }

  Vkc Build(const Grasp& grasp) const {
    auto vkc = BuildObjectVkc(robot_, object_, grasp, {.X_W_root = X_W_object_});
    EXPECT_TRUE(vkc.ok()) << vkc.status();
    return *std::move(vkc);
  }

  IkOptions Options(const Vkc& vkc) const {
    IkOptions options;
    options.num_threads = 2;
    auto w = RobotVectorToVkc(vkc, robot_.model, robot_.joint_weights, 1.0);
    EXPECT_TRUE(w.ok()) << w.status();
    options.joint_weights = *w;
    return options;
  }

  // The independent closure check; returns {position, rotation} error of F.
  std::pair<double, double> IndependentClosure(const Vkc& vkc, const Grasp& grasp, double phi,
                                               const Eigen::VectorXd& x) const {
    Eigen::VectorXd q(robot_.model.num_dofs);
    for (int d = 0; d < vkc.num_base_dofs + vkc.num_arm_dofs; ++d) {
      q[robot_.model.DofIndex(vkc.dofs[d].joint)] = x[d];
    }
    Data data(robot_.model);
    ForwardKinematics(robot_.model, data, q);
    std::map<std::string, double> values = object_.default_joint_values;
    values[object_.task_joints[0]] = phi;
    const auto X = TreeFk(object_.tree, Eigen::Isometry3d::Identity(), values);
    const Eigen::Isometry3d X_WF = data.X_WL[robot_.end_effector] * grasp.X_HG.inverse() *
                                   X.at(grasp.link).inverse() * X.at(object_.fixed_link);
    return {PositionError(X_WF, X_W_object_), RotationError(X_WF, X_W_object_)};
  }

  RobotDescription robot_;
  ObjectDescription object_;
  Eigen::Isometry3d X_W_object_;
};

TEST_P(VkcIk, ChainClosedAtRequestedObjectValue) {
  const JointDescription* joint = object_.tree.FindJoint(object_.task_joints[0]);
  ASSERT_NE(joint, nullptr);
  int solved = 0, attempted = 0;
  for (int g : {0, 1}) {
    const Grasp& grasp = object_.grasps[g];
    const Vkc vkc = Build(grasp);
    ASSERT_EQ(vkc.num_object_dofs, 1);
    const int object_dof = vkc.num_base_dofs + vkc.num_arm_dofs;
    const IkOptions options = Options(vkc);
    std::vector<IkGoal> goals;
    std::vector<double> phis;
    for (int i = 0; i < 8; ++i) {
      const double phi =
          joint->limits->lower + (joint->limits->upper - joint->limits->lower) * 0.8 * i / 7.0;
      phis.push_back(phi);
      ASSERT_OK_AND_ASSIGN(IkGoal goal,
                           MakeVkcGoal(vkc, std::map<std::string, double>{{joint->name, phi}}));
      goals.push_back(std::move(goal));
    }
    ASSERT_OK_AND_ASSIGN(const std::vector<IkResult> results, SolveVkcIk(vkc, goals, options));
    ChainWorkspace ws(vkc);
    Eigen::VectorXd h(vkc.num_residuals());
    for (size_t i = 0; i < goals.size(); ++i) {
      ++attempted;
      SCOPED_TRACE(::testing::Message()
                   << GetParam().object << " grasp " << grasp.name << " phi " << phis[i]);
      if (results[i].outcome != IkOutcome::kSuccess) continue;
      ++solved;
      ASSERT_OK_AND_ASSIGN(
          const Eigen::VectorXd q_O,
          ObjectValuesToVkc(vkc, std::map<std::string, double>{{joint->name, phis[i]}}));
      for (const IkSolution& s : results[i].solutions) {
        EXPECT_EQ(s.q[object_dof], q_O[0]);  // held exactly
        EXPECT_TRUE(::automoma::testing::WithinLimits(vkc.model, s.q));
        EXPECT_GT(s.q[2], -std::numbers::pi - 1e-12);  // continuous yaw wrapped
        EXPECT_LE(s.q[2], std::numbers::pi);
        ChainResidual(vkc, ws, s.q, h);
        EXPECT_LE(h.head<3>().norm(), options.tolerance.position);
        EXPECT_LE(h.tail<3>().norm(), options.tolerance.rotation);
        const auto [ep, er] = IndependentClosure(vkc, grasp, phis[i], s.q);
        EXPECT_LE(ep, options.tolerance.position);
        EXPECT_LE(er, options.tolerance.rotation);
        EXPECT_NEAR(ep, s.position_error, 1e-9);
        EXPECT_NEAR(er, s.rotation_error, 1e-9);
      }
    }
  }
  EXPECT_EQ(solved, attempted) << GetParam().object;
}

// Pipeline mode (DESIGN.md §3 steps 1–2): one state, many seeds, unique then
// clustered into at most K diverse, valid configurations.
TEST_P(VkcIk, ManySeedsClusteredIntoDiverseStarts) {
  const Grasp& grasp = object_.grasps[0];
  const Vkc vkc = Build(grasp);
  IkOptions options = Options(vkc);
  options.num_seeds = 256;
  options.seeds_per_wave = 16;
  options.enough_solutions = 0;
  options.max_clusters = 8;
  options.unique_distance = 0.2;
  const double phi = 0.3 * object_.tree.FindJoint(object_.task_joints[0])->limits->upper;
  ASSERT_OK_AND_ASSIGN(
      const IkGoal goal,
      MakeVkcGoal(vkc, std::map<std::string, double>{{object_.task_joints[0], phi}}));
  ASSERT_OK_AND_ASSIGN(const std::vector<IkResult> results,
                       SolveVkcIk(vkc, std::vector<IkGoal>{goal}, options));
  const IkResult& r = results[0];
  ASSERT_EQ(r.outcome, IkOutcome::kSuccess);
  EXPECT_EQ(r.seeds_tried, 256);
  EXPECT_GT(r.num_unique, 8);
  ASSERT_LE(r.solutions.size(), 8u);
  EXPECT_GE(r.solutions.size(), 7u);
  const JointMetric metric = JointMetric::ForModel(vkc.model, options.joint_weights);
  for (size_t a = 0; a < r.solutions.size(); ++a) {
    const auto [ep, er] = IndependentClosure(vkc, grasp, phi, r.solutions[a].q);
    EXPECT_LE(ep, options.tolerance.position);
    EXPECT_LE(er, options.tolerance.rotation);
    for (size_t b = 0; b < a; ++b)
      EXPECT_GT(metric.Distance(r.solutions[a].q, r.solutions[b].q), 0.2);
  }
  std::cout << "[ info ] " << GetParam().object << ": " << r.num_converged
            << "/256 seeds converged, " << r.num_unique << " unique, " << r.solutions.size()
            << " clusters, " << r.solve_time_s << " s CPU\n";
}

INSTANTIATE_TEST_SUITE_P(ProjectObjects, VkcIk,
                         ::testing::Values(Scene{"wall_cabinet", Eigen::Vector3d(1.6, 0.0, 1.3)},
                                           Scene{"base_cabinet_drawer",
                                                 Eigen::Vector3d(1.4, 0.3, 0.0)}),
                         [](const auto& info) { return std::string(info.param.object); });

TEST(VkcGoal, RejectsBadObjectValues) {
  ASSERT_OK_AND_ASSIGN(
      const RobotDescription robot,
      LoadRobotConfig(::automoma::testing::ProjectFile("configs/robots/summit_franka.yaml")));
  ASSERT_OK_AND_ASSIGN(
      const ObjectDescription object,
      LoadObjectConfig(::automoma::testing::ProjectFile("configs/objects/wall_cabinet.yaml")));
  ASSERT_OK_AND_ASSIGN(const Vkc vkc, BuildObjectVkc(robot, object, object.grasps[0]));
  EXPECT_THAT(MakeVkcGoal(vkc, Eigen::VectorXd::Zero(2)),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("object values have size 2; the VKC has 1")));
  EXPECT_THAT(MakeVkcGoal(vkc, std::map<std::string, double>{{"door_joint", 2.5}}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("is outside its limits")));
  EXPECT_THAT(MakeVkcGoal(vkc, std::map<std::string, double>{}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("door_joint")));
  EXPECT_THAT(RobotVectorToVkc(vkc, robot.model, Eigen::VectorXd::Zero(3), 1.0),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("robot vector has size 3")));
}

}  // namespace
}  // namespace automoma
