// IK on the project's second robot, lifter7 (configs/robots/lifter7.yaml: a
// prismatic torso lift and a 7-DoF arm with continuous roll joints, its TCP
// approaching along x), on the arm alone (the virtual base held): targets
// are KDL FK of random configurations, every solution is checked by KDL
// (tests/kinematics/kdl_reference, urdfdom → KDL, no engine code) and
// against the limits.

#include <gtest/gtest.h>

#include <iostream>
#include <random>

#include "engine/ik/ik.h"
#include "engine/kinematics/robot.h"
#include "tests/common/assets.h"
#include "tests/common/status_matchers.h"
#include "tests/ik/ik_test_util.h"

namespace automoma {
namespace {

using ::automoma::testing::BuildKdlReference;
using ::automoma::testing::KdlJointArray;
using ::automoma::testing::KdlReference;
using ::automoma::testing::PositionError;
using ::automoma::testing::RandomConfiguration;
using ::automoma::testing::RotationError;
using ::automoma::testing::WithinLimits;

TEST(Lifter7Ik, ReachableTargetsSolvedAndVerifiedByKdl) {
  ASSERT_OK_AND_ASSIGN(
      const RobotDescription robot,
      LoadRobotConfig(::automoma::testing::ProjectFile("configs/robots/lifter7.yaml")));
  KdlReference kdl;
  std::string error;
  ASSERT_TRUE(BuildKdlReference(::automoma::testing::FileText(::automoma::testing::ProjectFile(
                                    "configs/robots/lifter7.urdf")),
                                kdl, error))
      << error;
  KDL::TreeFkSolverPos_recursive fk(kdl.tree);
  const Model& model = robot.model;
  // KDL's tree has no virtual base: the arm's pose relative to base_link.
  auto kdl_tcp = [&](const Eigen::VectorXd& q) {
    std::map<std::string, double> values = {{"l_gripper_finger_joint", 0.045},
                                            {"r_gripper_finger_joint", 0.045}};
    for (int d = 3; d < model.num_dofs; ++d) values[model.dof_names[d]] = q[d];
    KDL::Frame F;
    fk.JntToCart(KdlJointArray(kdl, values), F, "gripper_tcp");
    return ::automoma::testing::FromKdlFrame(F);
  };
  ASSERT_EQ(model.dof_names[0], "base_x");
  std::mt19937 rng(7);
  std::vector<IkGoal> goals;
  std::vector<Eigen::Isometry3d> targets;
  for (int i = 0; i < 300; ++i) {
    Eigen::VectorXd q = RandomConfiguration(model, rng);
    q.head(3).setZero();
    targets.push_back(kdl_tcp(q));
    IkGoal g;
    g.poses.push_back(
        PoseTarget{robot.end_effector, Eigen::Isometry3d::Identity(), targets.back(), kFullPose});
    g.fixed_dofs = {{0, 0.0}, {1, 0.0}, {2, 0.0}};  // the base stays at the origin
    goals.push_back(std::move(g));
  }
  IkOptions options;
  options.tolerance = IkTolerance::Strict();
  options.num_threads = 2;
  ASSERT_OK_AND_ASSIGN(const std::vector<IkResult> results, SolveIk(model, goals, options));
  int success = 0;
  for (size_t t = 0; t < targets.size(); ++t) {
    if (results[t].outcome != IkOutcome::kSuccess) continue;
    ++success;
    for (const IkSolution& s : results[t].solutions) {
      EXPECT_TRUE(WithinLimits(model, s.q));
      const Eigen::Isometry3d X = kdl_tcp(s.q);
      EXPECT_LE(PositionError(X, targets[t]), 1e-3) << t;
      EXPECT_LE(RotationError(X, targets[t]), 0.01) << t;
    }
  }
  // A redundant arm (8 DoF with the torso) on reachable targets.
  EXPECT_GE(success, 294) << success << " of 300";
  std::cout << "[ info ] lifter7: " << success << "/300 targets solved (strict 1 mm / 0.01 rad)\n";
}

}  // namespace
}  // namespace automoma
