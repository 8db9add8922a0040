// MakeVkcTask: the one object + grasp → VkcTask assembly (engine/vkc/vkc_task.h).
// References: the object's declared constraint in its YAML, and the fixed
// link's world pose by an independent walk of the object tree (TreeFk).
#include "engine/vkc/vkc_task.h"

#include <gtest/gtest.h>

#include "engine/kinematics/robot.h"
#include "engine/objects/object_config.h"
#include "tests/common/assets.h"
#include "tests/common/status_matchers.h"
#include "tests/vkc/vkc_test_util.h"

namespace automoma {
namespace {

using ::automoma::testing::ProjectFile;

class VkcTaskTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto robot = LoadRobotConfig(ProjectFile("configs/robots/summit_franka.yaml"));
    ASSERT_TRUE(robot.ok()) << robot.status();
    robot_ = new RobotDescription(*std::move(robot));
  }
  static void TearDownTestSuite() { delete robot_; }
  static ObjectDescription Object(const std::string& name) {
    auto object = LoadObjectConfig(ProjectFile("configs/objects/" + name + ".yaml"));
    EXPECT_TRUE(object.ok()) << object.status();
    return object.ok() ? *std::move(object) : ObjectDescription{};
  }
  static RobotDescription* robot_;
};
RobotDescription* VkcTaskTest::robot_ = nullptr;

TEST_F(VkcTaskTest, UsesTheDeclaredConstraintAndRigidObjectsAreCarried) {
  const ObjectDescription chair = Object("chair");
  ASSERT_EQ(chair.constraint, ChainConstraint::kPlanar);
  ASSERT_OK_AND_ASSIGN(VkcTask task, MakeVkcTask(*robot_, chair, chair.grasps[0], {}));
  EXPECT_EQ(task.constraint, ChainConstraint::kPlanar);  // the CLI once built it as kFixed
  ASSERT_OK_AND_ASSIGN(
      task, MakeVkcTask(*robot_, chair, chair.grasps[0], {.constraint = ChainConstraint::kFixed}));
  EXPECT_EQ(task.constraint, ChainConstraint::kFixed);  // an explicit request wins

  const ObjectDescription box = Object("box");
  ASSERT_TRUE(box.is_rigid());
  ASSERT_OK_AND_ASSIGN(
      task, MakeVkcTask(*robot_, box, box.grasps[0], {.constraint = ChainConstraint::kFixed}));
  EXPECT_EQ(task.constraint, ChainConstraint::kFree);  // nothing holds a carried object

  const ObjectDescription cabinet = Object("wall_cabinet");
  ASSERT_OK_AND_ASSIGN(task, MakeVkcTask(*robot_, cabinet, cabinet.grasps[0], {}));
  EXPECT_EQ(task.constraint, ChainConstraint::kFixed);
  EXPECT_EQ(task.fixed_link, cabinet.fixed_link);
  EXPECT_EQ(task.task_joints, cabinet.task_joints);
  EXPECT_TRUE(task.X_HE.isApprox(RobotTcpInGrasp(*robot_, cabinet.grasps[0].X_HG), 1e-15));
}

TEST_F(VkcTaskTest, MergesJointValuesOverTheDefaultsAndRejectsUnknownNames) {
  const ObjectDescription cabinet = Object("wall_cabinet");
  const std::string joint = cabinet.task_joints.at(0);
  ASSERT_OK_AND_ASSIGN(const VkcTask task, MakeVkcTask(*robot_, cabinet, cabinet.grasps[0],
                                                       {.joint_values = {{joint, 0.7}}}));
  EXPECT_EQ(task.object_joint_values.at(joint), 0.7);
  EXPECT_EQ(task.object_joint_values.size(), cabinet.default_joint_values.size());
  const auto bad =
      MakeVkcTask(*robot_, cabinet, cabinet.grasps[0], {.joint_values = {{"no_such_joint", 1.0}}});
  EXPECT_EQ(bad.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(bad.status().message().find("no_such_joint"), std::string_view::npos) << bad.status();
  Eigen::Isometry3d nan_pose = Eigen::Isometry3d::Identity();
  nan_pose.translation().x() = std::nan("");
  EXPECT_EQ(
      MakeVkcTask(*robot_, cabinet, cabinet.grasps[0], {.X_W_root = nan_pose}).status().code(),
      absl::StatusCode::kInvalidArgument);
}

TEST_F(VkcTaskTest, FixesTheFixedLinkAtItsWorldPoseWhenItIsNotTheRoot) {
  // Re-root the cabinet under a link-only "mount" with an offset fixed joint.
  ObjectDescription cabinet = Object("wall_cabinet");
  KinematicTree& tree = cabinet.tree;
  LinkDescription mount;
  mount.name = "mount";
  JointDescription j;
  j.name = "mount_joint";
  j.type = JointType::kFixed;
  j.parent_link = "mount";
  j.child_link = tree.root_link;
  j.X_PJ = testing::Pose(Eigen::Vector3d(0.05, 0.1, 0.2), Eigen::Vector3d(0.0, 0.0, 0.3));
  tree.links.push_back(mount);
  tree.joints.push_back(j);
  tree.root_link = "mount";
  const Eigen::Isometry3d X_W_root =
      testing::Pose(Eigen::Vector3d(2.0, -0.3, 1.0), Eigen::Vector3d(0.1, 0.0, 2.0));
  ASSERT_OK_AND_ASSIGN(const VkcTask task,
                       MakeVkcTask(*robot_, cabinet, cabinet.grasps[0], {.X_W_root = X_W_root}));
  const auto fk = testing::TreeFk(tree, X_W_root, task.object_joint_values);
  EXPECT_TRUE(task.X_WO.isApprox(fk.at(cabinet.fixed_link), 1e-12));
  EXPECT_FALSE(task.X_WO.isApprox(X_W_root, 1e-3));
}

}  // namespace
}  // namespace automoma
