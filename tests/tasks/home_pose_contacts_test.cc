// A robot whose collision geometry touches in its home (retract) pose, as
// third-party robots often do (PR2's shoulder pan vs upper arm, 13 mm):
// validate::HomePoseContacts finds the pair, the loader's warning names it,
// and the planning context excuses it (the validator then passes a
// trajectory at the home pose) unless the robot YAML says
// `home_pose_contacts: check`, when the same trajectory is a self collision
// naming the two links. Reference for "they touch": FK of the tip bar's end
// against the base box's top (tests/common/folding_arm.h).

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "engine/kinematics/robot.h"
#include "engine/tasks/free_hand_motion.h"
#include "engine/tasks/planner.h"
#include "engine/validate/validator.h"
#include "tests/common/folding_arm.h"
#include "tests/common/status_matchers.h"
#include "tests/common/temp_dir.h"

namespace automoma::tasks {
namespace {

namespace fs = std::filesystem;
using ::automoma::testing::kFoldingArmRetract;
using ::automoma::testing::kFoldingArmUrdf;
using ::testing::AllOf;
using ::testing::Contains;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

RobotDescription LoadFoldingArm(const std::string& extra_yaml) {
  const ::automoma::testing::TempDir dir("automoma_home_pose");
  std::ofstream(dir / "arm.urdf") << kFoldingArmUrdf;
  std::ofstream(dir / "arm.yaml") << "urdf: arm.urdf\nend_effector_link: tip\n"
                                  << kFoldingArmRetract << extra_yaml;
  absl::StatusOr<RobotDescription> robot = LoadRobotConfig((dir / "arm.yaml").string());
  EXPECT_TRUE(robot.ok()) << robot.status();
  return robot.ok() ? *std::move(robot) : RobotDescription{};
}

TEST(HomePoseContacts, TheFoldedTipTouchesTheBase) {
  RobotDescription robot = LoadFoldingArm("");
  // Reference: the tip bar's far end is below the base's top and over it.
  Data data(robot.model);
  ForwardKinematics(robot.model, data, robot.retract_config);
  const Eigen::Vector3d end = data.X_WL[robot.model.LinkIndex("tip")] * Eigen::Vector3d(0, 0, 0.35);
  EXPECT_LT(end.z(), 0.1 - 0.01);
  EXPECT_LT(std::abs(end.x()), 0.4);
  // Straight up, nothing touches: the pair is not "always colliding".
  ASSERT_OK_AND_ASSIGN(const auto pairs, validate::HomePoseContacts(robot));
  using P = std::pair<std::string, std::string>;
  EXPECT_THAT(pairs, ElementsAre(P{"base", "tip"}));
  RobotDescription upright = robot;
  upright.retract_config.setZero();
  ASSERT_OK_AND_ASSIGN(const auto none, validate::HomePoseContacts(upright));
  EXPECT_TRUE(none.empty());
  // Pairs the robot already ignores are not reported again.
  RobotDescription ignoring = robot;
  ignoring.self_collision_ignore = {{"base", "tip"}};
  ASSERT_OK_AND_ASSIGN(const auto ignored, validate::HomePoseContacts(ignoring));
  EXPECT_TRUE(ignored.empty());
  // Found once at load: stored, and the warning names both links.
  EXPECT_FALSE(robot.home_pose_contacts.has_value());
  ASSERT_OK(validate::FindHomePoseContacts(robot));
  ASSERT_TRUE(robot.home_pose_contacts.has_value());
  EXPECT_EQ(*robot.home_pose_contacts, pairs);
  EXPECT_THAT(robot.warnings,
              Contains(AllOf(HasSubstr("base"), HasSubstr("tip"), HasSubstr("excused"))));
}

// A 3-sample trajectory resting at the home pose, validated by the planning
// context of the robot alone (free-hand VKC, no scene).
validate::ValidationReport ValidateAtHome(const RobotDescription& robot) {
  auto vkc = BuildFreeHandVkc(robot, Eigen::Isometry3d::Identity());
  EXPECT_TRUE(vkc.ok()) << vkc.status();
  auto ctx = BuildPlanningContext(*vkc, robot, nullptr, "");
  EXPECT_TRUE(ctx.ok()) << ctx.status();
  Eigen::MatrixXd X(robot.model.num_dofs, 3);
  for (int t = 0; t < 3; ++t) X.col(t) = robot.retract_config;
  return validate::ValidateTrajectory(*(*ctx)->validation, X, 0.1);
}

TEST(HomePoseContacts, ExcusedByDefaultCheckedOnRequest) {
  const validate::ValidationReport excused = ValidateAtHome(LoadFoldingArm(""));
  EXPECT_TRUE(excused.valid) << excused.message;
  EXPECT_TRUE(excused.self_collision_checked);
  // The same with the pairs found at load (the context takes them as given).
  RobotDescription loaded = LoadFoldingArm("");
  ASSERT_OK(validate::FindHomePoseContacts(loaded));
  EXPECT_TRUE(ValidateAtHome(loaded).valid);
  const RobotDescription strict = LoadFoldingArm("home_pose_contacts: check\n");
  EXPECT_FALSE(strict.excuse_home_pose_contacts);
  const validate::ValidationReport checked = ValidateAtHome(strict);
  EXPECT_FALSE(checked.valid);
  EXPECT_EQ(checked.kind, validate::ViolationKind::kSelfCollision) << checked.message;
  EXPECT_THAT(checked.links, Contains("tip"));
  EXPECT_THAT(checked.links, Contains("base"));
  // An explicit ignore pair excuses it too.
  const validate::ValidationReport listed = ValidateAtHome(
      LoadFoldingArm("home_pose_contacts: check\nself_collision_ignore: {base: [tip]}\n"));
  EXPECT_TRUE(listed.valid) << listed.message;
}

}  // namespace
}  // namespace automoma::tasks
