// The `automoma` CLI's local commands, run as a real process; its JSON is
// checked against the engine called in-process.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "absl/strings/str_cat.h"
#include "engine/kinematics/robot.h"
#include "engine/objects/object_config.h"
#include "engine/vkc/chain_constraint.h"
#include "engine/vkc/vkc.h"
#include "tests/common/assets.h"
#include "tests/common/run_command.h"
#include "tests/common/status_matchers.h"
#include "tests/service/server_process.h"

namespace automoma {
namespace {

using ::automoma::testing::ProjectFile;
using ::testing::HasSubstr;
using ::testing::Not;

using ::automoma::testing::RunCli;

Eigen::Vector3d Position(const nlohmann::json& link) {
  return {link["position"][0].get<double>(), link["position"][1].get<double>(),
          link["position"][2].get<double>()};
}

TEST(CliTest, FkOfRobotConfigMatchesEngine) {
  const std::string robot_yaml = ProjectFile("configs/robots/summit_franka.yaml");
  const auto result = RunCli("fk " + robot_yaml +
                             " --joint base_x=0.5 --joint base_yaw=0.7 --joint panda_joint2=0.4");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const auto json = nlohmann::json::parse(result.output);
  ASSERT_OK_AND_ASSIGN(RobotConfig config, ReadRobotConfigFile(robot_yaml));
  ASSERT_OK_AND_ASSIGN(RobotDescription robot, AssembleRobot(config));
  Eigen::VectorXd q = NeutralConfiguration(robot.model);
  q[robot.model.DofIndex("base_x")] = 0.5;
  q[robot.model.DofIndex("base_yaw")] = 0.7;
  q[robot.model.DofIndex("panda_joint2")] = 0.4;
  Data data(robot.model);
  ForwardKinematics(robot.model, data, q);
  ASSERT_EQ(json["links"].size(), static_cast<size_t>(robot.model.num_links));
  for (int i = 0; i < robot.model.num_links; ++i) {
    const auto& link = json["links"][robot.model.link_names[i]];
    EXPECT_NEAR((Position(link) - data.X_WL[i].translation()).norm(), 0, 1e-12)
        << robot.model.link_names[i];
  }
}

TEST(CliTest, FkOfVkcReportsChainResidual) {
  const std::string robot_yaml = ProjectFile("configs/robots/summit_franka.yaml");
  const std::string object_yaml = ProjectFile("configs/objects/wall_cabinet.yaml");
  const auto result =
      RunCli("fk --vkc " + robot_yaml + " " + object_yaml +
             " --grasp 2 --object-xyz 1.2 0.1 1.3 --object-joint door_joint=0.4 --link panda_tcp"
             " --joint door_joint=0.4");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const auto json = nlohmann::json::parse(result.output);
  ASSERT_EQ(json["chain_residual"].size(), 6u);
  ASSERT_EQ(json["links"].size(), 1u);

  ASSERT_OK_AND_ASSIGN(RobotConfig config, ReadRobotConfigFile(robot_yaml));
  ASSERT_OK_AND_ASSIGN(RobotDescription robot, AssembleRobot(config));
  ASSERT_OK_AND_ASSIGN(ObjectDescription object, LoadObjectConfig(object_yaml));
  VkcTask task;
  task.X_WO.translation() = Eigen::Vector3d(1.2, 0.1, 1.3);
  task.object_joint_values = {{"door_joint", 0.4}};
  task.grasp_link = object.grasps[2].link;
  task.X_HE = object.grasps[2].X_HG;
  task.task_joints = object.task_joints;
  ASSERT_OK_AND_ASSIGN(Vkc vkc, BuildVkc(MakeVkcRobot(robot), object.tree, task));
  Eigen::VectorXd x = NeutralConfiguration(vkc.model);
  x[vkc.model.DofIndex("door_joint")] = 0.4;
  ChainWorkspace ws(vkc);
  Eigen::VectorXd residual(vkc.num_residuals());
  ChainResidual(vkc, ws, x, residual);
  for (int i = 0; i < 6; ++i)
    EXPECT_NEAR(json["chain_residual"][i].get<double>(), residual[i], 1e-12);
  EXPECT_GT(residual.norm(), 1e-3);  // neutral robot pose does not reach the handle
}

TEST(CliTest, InspectShowsTreeDofsAndWarnings) {
  const auto result = RunCli("inspect " + ProjectFile("configs/objects/dishwasher.urdf"));
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_THAT(result.output, HasSubstr("door_joint"));
  EXPECT_THAT(result.output, HasSubstr("rack_joint"));
  EXPECT_THAT(result.output, HasSubstr("DoF: 2"));
  if (::automoma::testing::HaveSharedAssets()) {
    const auto counter =
        RunCli("inspect " + ::automoma::testing::SharedAsset(
                                "habitat_replicacad_test/kitchen_counter/kitchen_counter.urdf"));
    ASSERT_EQ(counter.exit_code, 0) << counter.output;
    EXPECT_THAT(counter.output, HasSubstr("commas in a number list"));
    EXPECT_THAT(counter.output, HasSubstr(".glb"));
  }
}

TEST(CliTest, FkOfVkcTakesTheFullObjectOrientation) {
  const std::string robot_yaml = ProjectFile("configs/robots/summit_franka.yaml");
  const std::string object_yaml = ProjectFile("configs/objects/wall_cabinet.yaml");
  const auto result =
      RunCli("fk --vkc " + robot_yaml + " " + object_yaml +
             " --grasp 0 --object-xyz 1.2 0.1 1.3 --object-rpy 0.1 -0.2 2.5 --link panda_tcp");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const auto json = nlohmann::json::parse(result.output);
  ASSERT_OK_AND_ASSIGN(RobotDescription robot, LoadRobotConfig(robot_yaml));
  ASSERT_OK_AND_ASSIGN(ObjectDescription object, LoadObjectConfig(object_yaml));
  VkcTask task;
  // Reference placement: R = Rz(yaw) Ry(pitch) Rx(roll) written out here.
  task.X_WO.translation() = Eigen::Vector3d(1.2, 0.1, 1.3);
  task.X_WO.linear() = (Eigen::AngleAxisd(2.5, Eigen::Vector3d::UnitZ()) *
                        Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitY()) *
                        Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()))
                           .toRotationMatrix();
  task.object_joint_values = object.default_joint_values;
  task.grasp_link = object.grasps[0].link;
  task.X_HE = object.grasps[0].X_HG;
  task.task_joints = object.task_joints;
  ASSERT_OK_AND_ASSIGN(Vkc vkc, BuildVkc(MakeVkcRobot(robot), object.tree, task));
  ChainWorkspace ws(vkc);
  Eigen::VectorXd residual(vkc.num_residuals());
  ChainResidual(vkc, ws, NeutralConfiguration(vkc.model), residual);
  for (int i = 0; i < 6; ++i)
    EXPECT_NEAR(json["chain_residual"][i].get<double>(), residual[i], 1e-12);
  const auto both =
      RunCli("fk --vkc " + robot_yaml + " " + object_yaml + " --object-yaw 1 --object-rpy 0 0 1");
  EXPECT_NE(both.exit_code, 0);
  EXPECT_THAT(both.output, HasSubstr("not both"));
}

TEST(CliTest, InspectOfAnObjectConfigListsItsGrasps) {
  const auto result = RunCli("inspect " + ProjectFile("configs/objects/fridge.yaml"));
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_THAT(result.output, HasSubstr("fixed link fridge_body"));
  EXPECT_THAT(result.output, HasSubstr("grasps: 6"));
  EXPECT_THAT(result.output, HasSubstr("front_upper"));
  const auto neither = RunCli("inspect " + ProjectFile("configs/jobs/default.yaml"));
  EXPECT_NE(neither.exit_code, 0);
  EXPECT_THAT(neither.output, HasSubstr("neither a robot config"));
}

TEST(CliTest, BadInputFailsWithMessage) {
  auto r = RunCli("fk " + ProjectFile("configs/robots/summit_franka.yaml") +
                  " --joint panda_joint2=abc");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("'panda_joint2=abc' is not NAME=VALUE"));
  r = RunCli("fk " + ProjectFile("configs/robots/summit_franka.yaml") + " --link nowhere");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("'nowhere' is not a link"));
  r = RunCli("inspect /no/such/file.urdf");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("/no/such/file.urdf"));
  r = RunCli("fk --vkc " + ProjectFile("configs/robots/summit_franka.yaml") + " " +
             ProjectFile("configs/objects/fridge.yaml") + " --grasp 40");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("--grasp 40 is out of range"));
}

TEST(CliTest, IkOnTheServerReachesTheTargetAndReportsErrors) {
  automoma::testing::ServerProcess server({"--config", ProjectFile("configs/server.yaml")});
  ASSERT_TRUE(server.started()) << server.error();
  const std::string robot_yaml = ProjectFile("configs/robots/summit_franka.yaml");
  // Target: the TCP at a known configuration (independent FK in-process).
  ASSERT_OK_AND_ASSIGN(RobotConfig config, ReadRobotConfigFile(robot_yaml));
  ASSERT_OK_AND_ASSIGN(RobotDescription robot, AssembleRobot(config));
  Eigen::VectorXd q = NeutralConfiguration(robot.model);
  q[robot.model.DofIndex("panda_joint2")] = 0.3;
  q[robot.model.DofIndex("panda_joint4")] = -2.0;
  q[robot.model.DofIndex("panda_joint6")] = 1.8;
  Data data(robot.model);
  ForwardKinematics(robot.model, data, q);
  const Eigen::Isometry3d X = data.X_WL[robot.end_effector];
  const Eigen::Quaterniond quat(X.linear());
  char args[512];
  std::snprintf(
      args, sizeof args,
      "--server %s ik %s --xyz %.17g %.17g %.17g --quat %.17g %.17g %.17g %.17g --random-seed 2",
      server.grpc_address().c_str(), robot_yaml.c_str(), X.translation().x(), X.translation().y(),
      X.translation().z(), quat.w(), quat.x(), quat.y(), quat.z());
  const auto result = RunCli(args);
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const auto json = nlohmann::json::parse(result.output);
  EXPECT_EQ(json["status"], "SUCCESS");
  EXPECT_THAT(json["model_id"].get<std::string>(), ::testing::StartsWith("robot-"));
  ASSERT_GE(json["solutions"].size(), 1u);
  Eigen::VectorXd solution(robot.model.num_dofs);
  for (int i = 0; i < robot.model.num_dofs; ++i)
    solution[i] = json["solutions"][0]["joints"][robot.model.dof_names[i]].get<double>();
  ForwardKinematics(robot.model, data, solution);
  EXPECT_LT((data.X_WL[robot.end_effector].translation() - X.translation()).norm(), 5e-3);
  EXPECT_LT(Eigen::Quaterniond(data.X_WL[robot.end_effector].linear()).angularDistance(quat), 0.05);

  // Unreachable: exit 4 with IK_FAIL in the JSON; bad input: exit 1 with the code.
  const auto far =
      RunCli("--server " + server.grpc_address() + " ik " + robot_yaml + " --xyz 40 0 1 --seeds 8");
  EXPECT_EQ(far.exit_code, 4) << far.output;
  EXPECT_THAT(far.output, HasSubstr("IK_FAIL"));
  const auto bad = RunCli("--server " + server.grpc_address() + " ik " + robot_yaml +
                          " --xyz 1 0 1 --link nowhere");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_THAT(bad.output, HasSubstr("INVALID_ARGUMENT"));
  EXPECT_THAT(bad.output, HasSubstr("'nowhere' is not a link"));
}

TEST(CliTest, PlanThenValidateOnTheServer) {
  automoma::testing::ServerProcess server({"--config", ProjectFile("configs/server.yaml")});
  ASSERT_TRUE(server.started()) << server.error();
  const std::string files = ProjectFile("configs/robots/summit_franka.yaml") + " " +
                            ProjectFile("configs/objects/wall_cabinet.yaml");
  const std::string vkc_args = files + " --object-xyz 1.1 0 0.9";
  const std::string prefix = "--server " + server.grpc_address() + " ";
  const auto planned =
      RunCli(prefix + "plan " + vkc_args + " --from 0 --to 0.7 --seeds 32 --random-seed 7");
  ASSERT_EQ(planned.exit_code, 0) << planned.output;
  const auto json = nlohmann::json::parse(planned.output);
  EXPECT_EQ(json["status"], "SUCCESS");
  EXPECT_EQ(json["validation"]["verdict"], "SUCCESS");
  const auto& trajectory = json["trajectory"];
  ASSERT_GE(trajectory["positions"].size(), 2u);

  // Independent: the same VKC in-process; the chain stays closed and the door ends at 0.7 rad.
  ASSERT_OK_AND_ASSIGN(RobotConfig config,
                       ReadRobotConfigFile(ProjectFile("configs/robots/summit_franka.yaml")));
  ASSERT_OK_AND_ASSIGN(RobotDescription robot, AssembleRobot(config));
  ASSERT_OK_AND_ASSIGN(ObjectDescription object,
                       LoadObjectConfig(ProjectFile("configs/objects/wall_cabinet.yaml")));
  VkcTask task;
  task.X_WO.translation() = Eigen::Vector3d(1.1, 0, 0.9);
  task.object_joint_values = object.default_joint_values;
  task.grasp_link = object.grasps[0].link;
  task.X_HE = object.grasps[0].X_HG;
  task.task_joints = object.task_joints;
  ASSERT_OK_AND_ASSIGN(Vkc vkc, BuildVkc(MakeVkcRobot(robot), object.tree, task));
  ASSERT_EQ(trajectory["joint_names"].get<std::vector<std::string>>(), vkc.model.dof_names);
  ChainWorkspace ws(vkc);
  Eigen::VectorXd residual(vkc.num_residuals()), x(vkc.num_dofs());
  for (const auto& row : trajectory["positions"]) {
    for (int i = 0; i < x.size(); ++i) x[i] = row[i].get<double>();
    ChainResidual(vkc, ws, x, residual);
    EXPECT_LT(residual.norm(), 0.02);
  }
  ASSERT_OK_AND_ASSIGN(auto end, VkcToObjectValues(vkc, x.tail(vkc.num_object_dofs)));
  EXPECT_NEAR(end.at(object.task_joints[0]), 0.7, 1e-6);

  // The printed trajectory validates; with one arm joint bent mid-way it does not.
  const std::string dir = ::testing::TempDir();
  { std::ofstream(dir + "/planned.json") << planned.output; }
  const auto valid =
      RunCli(prefix + "validate " + files + " " + dir + "/planned.json --object-xyz 1.1 0 0.9");
  EXPECT_EQ(valid.exit_code, 0) << valid.output;
  EXPECT_THAT(valid.output, HasSubstr("\"verdict\": \"SUCCESS\""));
  nlohmann::json bent = json["trajectory"];
  const size_t k = bent["positions"].size() / 2;
  bent["positions"][k][vkc.num_base_dofs + 1] =
      bent["positions"][k][vkc.num_base_dofs + 1].get<double>() + 0.3;
  { std::ofstream(dir + "/bent.json") << bent.dump(); }
  const auto invalid = RunCli(prefix + "validate " + files + " " + dir +
                              "/bent.json --object-xyz 1.1 0 0.9 --no-limits");
  ASSERT_EQ(invalid.exit_code, 4) << invalid.output;
  const auto report = nlohmann::json::parse(invalid.output);
  EXPECT_EQ(report["verdict"], "CONSTRAINT_VIOLATED");
  EXPECT_EQ(report["first_violation_waypoint"], static_cast<int>(k));
  const auto missing = RunCli(prefix + "validate " + files + " " + dir + "/none.json");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_THAT(missing.output, HasSubstr("NOT_FOUND"));
}

// `automoma plan --robot-only`: a joint goal and a link-pose goal of the
// robot alone (PlanMotion). The joint plan starts and ends where asked; the
// pose plan's last row puts the TCP at the target (FK in-process); flags
// that do not go together are refused with a message, exit 1.
TEST(CliTest, PlanTheRobotAloneOnTheServer) {
  automoma::testing::ServerProcess server({"--config", ProjectFile("configs/server.yaml")});
  ASSERT_TRUE(server.started()) << server.error();
  const std::string robot_yaml = ProjectFile("configs/robots/summit_franka.yaml");
  ASSERT_OK_AND_ASSIGN(RobotDescription robot, LoadRobotConfig(robot_yaml));
  auto csv = [](const Eigen::VectorXd& v) {
    std::string s;
    for (Eigen::Index i = 0; i < v.size(); ++i) absl::StrAppend(&s, i ? "," : "", v[i]);
    return s;
  };
  Eigen::VectorXd start = robot.retract_config, goal = robot.retract_config;
  goal[robot.model.DofIndex("base_x")] += 0.4;
  goal[robot.model.DofIndex("panda_joint1")] += 0.5;
  const std::string prefix =
      "--server " + server.grpc_address() + " plan --robot-only " + robot_yaml + " ";
  const auto planned = RunCli(prefix + "--start " + csv(start) + " --goal-joints " + csv(goal) +
                              " --seeds 16 --random-seed 3 --trajopt-seeds 3");
  ASSERT_EQ(planned.exit_code, 0) << planned.output;
  const auto json = nlohmann::json::parse(planned.output);
  EXPECT_EQ(json["status"], "SUCCESS");
  EXPECT_EQ(json["validation"]["verdict"], "SUCCESS");
  EXPECT_THAT(json["robot_id"].get<std::string>(), ::testing::StartsWith("robot-"));
  EXPECT_NE(json["source"], "PLAN_SOURCE_UNSPECIFIED");
  ASSERT_EQ(json["trajectory"]["joint_names"].get<std::vector<std::string>>(),
            robot.model.dof_names);
  const auto& rows = json["trajectory"]["positions"];
  ASSERT_GE(rows.size(), 2u);
  for (int i = 0; i < robot.model.num_dofs; ++i) {
    EXPECT_NEAR(rows[0][i].get<double>(), start[i], 1e-6) << robot.model.dof_names[i];
    EXPECT_NEAR(rows[rows.size() - 1][i].get<double>(), goal[i], 1e-6) << robot.model.dof_names[i];
  }

  // Without --start: the robot's retract pose.
  const auto from_retract = RunCli(prefix + "--goal-joints " + csv(goal) + " --random-seed 3");
  ASSERT_EQ(from_retract.exit_code, 0) << from_retract.output;
  const auto retract_json = nlohmann::json::parse(from_retract.output);
  for (int i = 0; i < robot.model.num_dofs; ++i) {
    EXPECT_NEAR(retract_json["trajectory"]["positions"][0][i].get<double>(),
                robot.retract_config[i], 1e-6)
        << robot.model.dof_names[i];
  }

  // A link-pose goal with the base held: the TCP of a configuration chosen here.
  Eigen::VectorXd posed = start;
  posed[robot.model.DofIndex("panda_joint2")] += 0.4;
  Data data(robot.model);
  ForwardKinematics(robot.model, data, posed);
  const Eigen::Isometry3d X = data.X_WL[robot.end_effector];
  const Eigen::Quaterniond q(X.linear());
  const std::string pose =
      absl::StrCat(X.translation().x(), ",", X.translation().y(), ",", X.translation().z(), ",",
                   q.w(), ",", q.x(), ",", q.y(), ",", q.z());
  const auto reached = RunCli(prefix + "--start " + csv(start) + " --goal-pose " + pose +
                              " --axis-mask 1,1,1,1,1,1 --fixed-base --random-seed 3");
  ASSERT_EQ(reached.exit_code, 0) << reached.output;
  const auto pose_json = nlohmann::json::parse(reached.output);
  ASSERT_EQ(pose_json["status"], "SUCCESS") << reached.output;
  const auto& last = pose_json["trajectory"]["positions"].back();
  Eigen::VectorXd end(robot.model.num_dofs);
  for (int i = 0; i < end.size(); ++i) end[i] = last[i].get<double>();
  ForwardKinematics(robot.model, data, end);
  EXPECT_LT((data.X_WL[robot.end_effector].translation() - X.translation()).norm(), 1e-3);
  for (const char* base : {"base_x", "base_y", "base_yaw"})
    EXPECT_NEAR(end[robot.model.DofIndex(base)], start[robot.model.DofIndex(base)], 1e-9) << base;

  // Refused before any call: both goals, a short vector, a stray flag.
  const auto both = RunCli(prefix + "--goal-joints " + csv(goal) + " --goal-pose " + pose);
  EXPECT_EQ(both.exit_code, 1);
  EXPECT_THAT(both.output, HasSubstr("--goal-joints v1,v2,... or --goal-pose"));
  const auto short_goal = RunCli(prefix + "--goal-joints 0,1,2");
  EXPECT_EQ(short_goal.exit_code, 1);
  EXPECT_THAT(short_goal.output, HasSubstr("--goal-joints has 3 values"));
  const auto mask = RunCli(prefix + "--goal-joints " + csv(goal) + " --axis-mask 1,1,1,1,1,0");
  EXPECT_EQ(mask.exit_code, 1);
  EXPECT_THAT(mask.output, HasSubstr("--link and --axis-mask go with --goal-pose"));
  const auto stray = RunCli("--server " + server.grpc_address() + " plan " + robot_yaml +
                            " --goal-joints " + csv(goal));
  EXPECT_EQ(stray.exit_code, 1);
  EXPECT_THAT(stray.output, HasSubstr("need --robot-only"));
  const auto with_object = RunCli(prefix + ProjectFile("configs/objects/wall_cabinet.yaml") +
                                  " --goal-joints " + csv(goal));
  EXPECT_EQ(with_object.exit_code, 1);
  EXPECT_THAT(with_object.output, HasSubstr("--robot-only plans the robot alone"));
  // The server's refusal comes back with its code: a NaN start.
  const auto nan = RunCli(prefix + "--start nan," + csv(start.tail(start.size() - 1)) +
                          " --goal-joints " + csv(goal));
  EXPECT_EQ(nan.exit_code, 1);
  EXPECT_THAT(nan.output, HasSubstr("INVALID_ARGUMENT"));
  EXPECT_THAT(nan.output, HasSubstr("items[0].start"));
}

// `automoma plan ... --goal-xyz X Y Z --goal-rpy R P Y`: a planar push of the
// chair (its declared constraint) to an object pose; the chair's root ends
// there by FK of the VKC built in-process, on the floor all along; the
// joint form and the pose form together are refused.
TEST(CliTest, PlanAChairPushToAnObjectPoseOnTheServer) {
  automoma::testing::ServerProcess server({"--config", ProjectFile("configs/server.yaml")});
  ASSERT_TRUE(server.started()) << server.error();
  const std::string files = ProjectFile("configs/robots/summit_franka.yaml") + " " +
                            ProjectFile("configs/objects/chair.yaml");
  const std::string prefix =
      "--server " + server.grpc_address() + " plan " + files + " --object-xyz 1 0 0 ";
  const auto planned = RunCli(prefix + "--goal-xyz 1.4 0.1 0 --goal-rpy 0 0 0.2 --random-seed 3");
  ASSERT_EQ(planned.exit_code, 0) << planned.output;
  const auto json = nlohmann::json::parse(planned.output);
  EXPECT_EQ(json["status"], "SUCCESS");
  EXPECT_EQ(json["validation"]["verdict"], "SUCCESS");

  ASSERT_OK_AND_ASSIGN(RobotConfig config,
                       ReadRobotConfigFile(ProjectFile("configs/robots/summit_franka.yaml")));
  ASSERT_OK_AND_ASSIGN(RobotDescription robot, AssembleRobot(config));
  ASSERT_OK_AND_ASSIGN(ObjectDescription object,
                       LoadObjectConfig(ProjectFile("configs/objects/chair.yaml")));
  VkcTask task;
  task.fixed_link = object.fixed_link;
  task.X_WO.translation() = Eigen::Vector3d(1, 0, 0);
  task.grasp_link = object.grasps[0].link;
  task.X_HE = object.grasps[0].X_HG;
  task.constraint = ChainConstraint::kPlanar;
  ASSERT_OK_AND_ASSIGN(Vkc vkc, BuildVkc(MakeVkcRobot(robot), object.tree, task));
  const auto& trajectory = json["trajectory"];
  ASSERT_EQ(trajectory["joint_names"].get<std::vector<std::string>>(), vkc.model.dof_names);
  Data data(vkc.model);
  const int root = vkc.ObjectLinkIndex(object.tree.root_link);
  Eigen::VectorXd x(vkc.num_dofs());
  Eigen::Isometry3d X_WF = Eigen::Isometry3d::Identity();
  for (const auto& row : trajectory["positions"]) {
    for (int i = 0; i < x.size(); ++i) x[i] = row[i].get<double>();
    ForwardKinematics(vkc.model, data, x);
    X_WF = ObjectLinkPose(vkc, data, root);
    EXPECT_LT(std::abs(X_WF.translation().z()), 1e-3);
  }
  EXPECT_LT((X_WF.translation() - Eigen::Vector3d(1.4, 0.1, 0)).norm(), 1e-3);
  EXPECT_NEAR(std::atan2(X_WF.linear()(1, 0), X_WF.linear()(0, 0)), 0.2, 0.01);

  const auto both = RunCli(prefix + "--from 0 --to 1 --goal-xyz 1.4 0 0");
  EXPECT_EQ(both.exit_code, 1);
  EXPECT_THAT(both.output, HasSubstr("not both"));
}

// `automoma --server ADDR generate JOB.yaml --out DIR`: the job runs on the
// server (GenerateDataset); the CLI's totals agree with the manifest the
// server wrote, and the per-scene table is printed from it.
TEST(CliTest, GenerateOnTheServerWritesTheManifestItReports) {
  const std::string root =
      ::testing::TempDir() + "/automoma_cli_generate_" + std::to_string(::getpid());
  std::filesystem::remove_all(root);
  std::filesystem::create_directories(root);
  automoma::testing::ServerProcess server({"--config", ProjectFile("configs/server.yaml"),
                                           "--asset-root", ProjectFile("configs"), "--asset-root",
                                           root});
  ASSERT_TRUE(server.started()) << server.error();
  {
    std::ofstream job(root + "/job.yaml");
    job << "name: cli_remote\n"
        << "robot: " << ProjectFile("configs/robots/summit_franka.yaml") << "\n"
        << "scenes: [" << ProjectFile("configs/scenes/kitchen_basic.yaml") << "]\n"
        << "objects:\n  - element: wall_cabinet\n    grasps: [front_center]\n    tasks:\n"
        << "      - {name: open_door, start: {door_joint: 0.0}, goal: {door_joint: 0.6}}\n"
        << "trajectories_per_unit: 2\nik: {seeds: 32, clusters: 2}\nseed: 5\n"
        << "output: {dir: " << root << "/unused, format: hdf5}\n";
  }
  const auto result = RunCli("--server " + server.grpc_address() + " generate " + root +
                             "/job.yaml --out " + root + "/out");
  ASSERT_EQ(result.exit_code, 0) << result.output << "\n" << server.Stderr();
  EXPECT_THAT(result.output, HasSubstr("throughput (server):"));
  EXPECT_THAT(result.output, HasSubstr("kitchen_basic"));  // the per-scene table from the manifest
  std::ifstream manifest_file(root + "/out/manifest.json");
  ASSERT_TRUE(manifest_file.good()) << result.output;
  const nlohmann::json manifest = nlohmann::json::parse(manifest_file);
  int64_t valid = 0, attempted = 0;
  for (const auto& file : manifest.at("files")) {
    valid += file.value("valid", int64_t{0});
    attempted += file.value("attempted", int64_t{0});
  }
  EXPECT_EQ(attempted, 2);
  EXPECT_THAT(result.output, HasSubstr(absl::StrCat(valid, " valid of ", attempted, " attempted")));
  // A job outside the server's asset roots is refused with the server's message.
  const auto escape = RunCli("--server " + server.grpc_address() + " generate /etc/hostname");
  EXPECT_NE(escape.exit_code, 0);
  EXPECT_THAT(escape.output, HasSubstr("PERMISSION_DENIED"));
  std::filesystem::remove_all(root);
}

// `automoma load`, `cache`, `evict` against a real server: the id printed by
// load is listed by cache, evict removes it, and bad input is refused.
TEST(CliTest, LoadCacheEvictOnTheServer) {
  automoma::testing::ServerProcess server({"--config", ProjectFile("configs/server.yaml")});
  ASSERT_TRUE(server.started()) << server.error();
  const std::string prefix = "--server " + server.grpc_address() + " ";
  const auto loaded =
      RunCli(prefix + "load robot " + ProjectFile("configs/robots/summit_franka.yaml"));
  ASSERT_EQ(loaded.exit_code, 0) << loaded.output;
  const std::string id = nlohmann::json::parse(loaded.output).at("robot_id");
  EXPECT_EQ(id.rfind("robot-", 0), 0u) << id;
  const auto again =
      RunCli(prefix + "load robot " + ProjectFile("configs/robots/summit_franka.yaml"));
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(nlohmann::json::parse(again.output).at("robot_id"), id);  // content hash: same id
  const auto listed = RunCli(prefix + "cache --kind robot");
  ASSERT_EQ(listed.exit_code, 0) << listed.output;
  EXPECT_THAT(listed.output, HasSubstr(id));
  const auto evicted = RunCli(prefix + "evict " + id);
  ASSERT_EQ(evicted.exit_code, 0) << evicted.output;
  EXPECT_THAT(evicted.output, HasSubstr(id));
  const auto after = RunCli(prefix + "cache --kind robot");
  ASSERT_EQ(after.exit_code, 0) << after.output;
  EXPECT_THAT(after.output, Not(HasSubstr(id)));
  const auto missing = RunCli(prefix + "load scene /no/such/scene.yaml");
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_THAT(missing.output, HasSubstr("PERMISSION_DENIED"));  // outside the asset roots
  const auto nothing = RunCli(prefix + "evict");
  EXPECT_NE(nothing.exit_code, 0);
  EXPECT_THAT(nothing.output, HasSubstr("give entry ids or --all"));
}

}  // namespace
}  // namespace automoma
