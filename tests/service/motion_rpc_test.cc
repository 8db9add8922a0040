// PlanMotion (robot-only planning) and LoadRobot.collision_spheres over a
// real socket against the real server binary. References are independent
// of the server: the returned trajectories are re-validated by a validator
// built here from the robot config and the scene text (exact FCL checks,
// limits, velocities), link poses come from the ForwardKinematics RPC and
// are compared with targets computed here, the grasp pose from FK of the
// object's URDF tree (TreeFk, no VKC). Bad input gets precise codes and
// leaves the server healthy.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "absl/strings/str_cat.h"
#include "client/client.h"
#include "client/http_get.h"
#include "engine/collision/sphere_model.h"
#include "engine/common/status_macros.h"
#include "engine/kinematics/robot.h"
#include "engine/objects/object_config.h"
#include "engine/scene/scene.h"
#include "engine/tasks/free_hand_motion.h"
#include "engine/validate/collision_world.h"
#include "engine/validate/validator.h"
#include "tests/common/assets.h"
#include "tests/common/status_matchers.h"
#include "tests/common/temp_dir.h"
#include "tests/service/rpc_fixture.h"
#include "tests/vkc/vkc_test_util.h"

namespace automoma {
namespace {

using ::automoma::testing::FileText;
using ::automoma::testing::ProjectFile;
using ::automoma::testing::StatusIs;
using ::testing::HasSubstr;

const char* const kRobotYaml = "configs/robots/summit_franka.yaml";

// A room with a pillar in the middle: the straight base path from x = −1.2
// to x = +1.2 runs through it.
const char* const kPillarScene = R"(name: pillar_room
bounds: {min: [-2.5, -2.5, -0.05], max: [2.5, 2.5, 2.0]}
elements:
  - {name: floor, type: box, size: [5.0, 5.0, 0.05], xyz: [0, 0, -0.025], tags: [floor]}
  - {name: pillar, type: box, size: [0.4, 0.4, 1.5], xyz: [0, 0, 0.75]}
)";

double Angle(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  return Eigen::AngleAxisd(A.transpose() * B).angle();
}

double MetricValue(const std::string& body, const std::string& name,
                   const std::vector<std::string>& parts) {
  std::istringstream lines(body);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind(name + "{", 0) != 0 && line.rfind(name + " ", 0) != 0) continue;
    bool all = true;
    for (const auto& part : parts) all = all && line.find(part) != std::string::npos;
    if (all) return std::stod(line.substr(line.rfind(' ') + 1));
  }
  return -1;
}

// The robot as the test process assembles it (the server's is not used).
const RobotDescription& Robot() {
  static const RobotDescription* robot = [] {
    auto r = LoadRobotConfig(ProjectFile(kRobotYaml));
    EXPECT_TRUE(r.ok()) << r.status();
    return new RobotDescription(r.ok() ? *std::move(r) : RobotDescription{});
  }();
  return *robot;
}

// An independent validator of robot trajectories: the free-hand VKC (the
// robot alone) against `scene_text` (empty: free space), built here.
struct RobotValidator {
  std::shared_ptr<const Vkc> vkc;
  std::optional<validate::SceneCollisionWorld> world;
  std::optional<validate::ValidationContext> context;
};
absl::StatusOr<std::unique_ptr<RobotValidator>> MakeRobotValidator(const std::string& scene_text) {
  auto v = std::make_unique<RobotValidator>();
  AUTOMOMA_ASSIGN_OR_RETURN(v->vkc,
                            tasks::BuildFreeHandVkc(Robot(), Eigen::Isometry3d::Identity()));
  validate::ValidationContextOptions options;
  if (!scene_text.empty()) {
    AUTOMOMA_ASSIGN_OR_RETURN(const SceneDescription scene,
                              ParseScene(scene_text, "", "<test scene>"));
    AUTOMOMA_ASSIGN_OR_RETURN(v->world, validate::BuildCollisionWorld(scene));
    options.floor_elements = v->world->ElementsTagged(scene, "floor");
  }
  AUTOMOMA_ASSIGN_OR_RETURN(
      v->context, validate::MakeValidationContext(*v->vkc, &Robot(),
                                                  v->world ? &v->world->world : nullptr, options));
  return v;
}

validate::ValidationOptions StrictChecks() {
  validate::ValidationOptions o = validate::ValidationOptions::Strict();
  o.check_collision = true;
  o.check_limits = true;
  return o;
}

class MotionRpcTest : public ::automoma::testing::SharedServerTest<MotionRpcTest> {
 public:
  // Sphere files the tests write live here; the server may read them.
  static ::automoma::testing::TempDir& Dir() {
    static ::automoma::testing::TempDir dir("motion_rpc");
    return dir;
  }
  static std::vector<std::string> ServerArgs() {
    std::vector<std::string> args = {"--config",     ProjectFile("configs/server.yaml"),
                                     "--threads",    "2",
                                     "--asset-root", ProjectFile("configs"),
                                     "--asset-root", Dir().string()};
    if (::automoma::testing::HaveSharedAssets()) {
      args.push_back("--asset-root");
      args.push_back(::automoma::testing::SharedAssetsDir().string());
    }
    return args;
  }
  static constexpr double kDeadlineS = 600;

 protected:
  void SetUp() override {
    SharedServerTest::SetUp();
    if (HasFatalFailure()) return;
    ASSERT_OK_AND_ASSIGN(robot_, client_->LoadRobot(ProjectFile(kRobotYaml)));
    dofs_.assign(robot_.dof_names().begin(), robot_.dof_names().end());
    ASSERT_EQ(dofs_, Robot().model.dof_names);
  }

  // The retract pose with the base at (x, y, yaw).
  Eigen::VectorXd Retract(double x, double y, double yaw) const {
    Eigen::VectorXd q = Robot().retract_config;
    q[Robot().model.DofIndex("base_x")] = x;
    q[Robot().model.DofIndex("base_y")] = y;
    q[Robot().model.DofIndex("base_yaw")] = yaw;
    return q;
  }
  static v1::PlanOptions Options() {
    v1::PlanOptions o;
    o.set_num_seeds(16);
    o.set_random_seed(7);
    o.set_time_budget_s(120);
    o.mutable_validation()->set_strict(true);
    o.mutable_validation()->set_check_collision(true);
    o.mutable_validation()->set_check_limits(true);
    return o;
  }
  absl::StatusOr<std::string> PillarScene() {
    AUTOMOMA_ASSIGN_OR_RETURN(auto scene, client_->LoadScene(InlineAsset{kPillarScene}, 0.05));
    return scene.scene_id();
  }
  // The TCP pose of `x` by the ForwardKinematics RPC.
  absl::StatusOr<Eigen::Isometry3d> TcpOnServer(const Eigen::VectorXd& x) {
    AUTOMOMA_ASSIGN_OR_RETURN(auto poses, client_->ForwardKinematics(robot_.robot_id(), dofs_, {x},
                                                                     {Robot().end_effector_link}));
    return poses.at(0).at(Robot().end_effector_link);
  }
  // A request with one item whose fields the bad-input test breaks one by one.
  v1::PlanMotionRequest JointRequest(const Eigen::VectorXd& start, const Eigen::VectorXd& goal) {
    v1::PlanMotionRequest request;
    request.set_robot_id(robot_.robot_id());
    *request.mutable_options() = Options();
    v1::MotionItem* item = request.add_items();
    for (size_t i = 0; i < dofs_.size(); ++i) {
      item->mutable_start()->add_names(dofs_[i]);
      item->mutable_start()->add_values(start[i]);
      item->mutable_goal()->mutable_joints()->add_names(dofs_[i]);
      item->mutable_goal()->mutable_joints()->add_values(goal[i]);
    }
    return request;
  }

  v1::LoadRobotResponse robot_;
  std::vector<std::string> dofs_;
};

TEST_F(MotionRpcTest, JointGoalGoesAroundThePillarAndRevalidates) {
  ASSERT_OK_AND_ASSIGN(const std::string scene_id, PillarScene());
  const Eigen::VectorXd start = Retract(-1.2, 0.0, 0.0), goal = Retract(1.2, 0.0, 0.0);
  ASSERT_OK_AND_ASSIGN(const auto validator, MakeRobotValidator(kPillarScene));
  // The straight line is no answer: it runs the base through the pillar.
  Eigen::MatrixXd line(start.size(), 41);
  for (int k = 0; k <= 40; ++k) line.col(k) = start + (goal - start) * (k / 40.0);
  const validate::ValidationReport straight =
      validate::ValidateTrajectory(*validator->context, line, 0.5, StrictChecks());
  ASSERT_FALSE(straight.valid);
  EXPECT_EQ(straight.kind, validate::ViolationKind::kWorldCollision) << straight.message;

  v1::PlanOptions options = Options();
  options.set_scene_id(scene_id);
  ASSERT_OK_AND_ASSIGN(
      const auto answers,
      client_->PlanMotion(robot_.robot_id(), dofs_,
                          {MotionItemSpec{.start = start, .goal_joints = goal}}, options));
  ASSERT_EQ(answers.size(), 1u);
  const PlanAnswer& a = answers[0];
  ASSERT_EQ(a.status, v1::SUCCESS) << a.message;
  EXPECT_EQ(a.validation.verdict(), v1::SUCCESS);
  EXPECT_NE(a.source, v1::PLAN_SOURCE_UNSPECIFIED);
  std::cout << "[ info ] pillar: " << a.X.cols() << " samples at " << a.dt << " s, source "
            << v1::PlanSource_Name(a.source) << ", repairs " << a.spline_repairs << ", "
            << a.plan_time_s << " s\n";
  ASSERT_EQ(a.X.rows(), start.size());
  ASSERT_GT(a.X.cols(), 2);
  EXPECT_LT((a.X.col(0) - start).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((a.X.col(a.X.cols() - 1) - goal).cwiseAbs().maxCoeff(), 1e-6);
  // Independent re-validation of what came back, at its own spacing.
  const validate::ValidationReport report =
      validate::ValidateTrajectory(*validator->context, a.X, a.dt, StrictChecks());
  EXPECT_TRUE(report.valid) << report.message;
  EXPECT_TRUE(report.world_collision_checked);
  // It left the line: somewhere the base is off y = 0 by more than the pillar's half width.
  EXPECT_GT(a.X.row(Robot().model.DofIndex("base_y")).cwiseAbs().maxCoeff(), 0.2);
}

TEST_F(MotionRpcTest, LinkPoseGoalIsReachedOnTheActiveAxes) {
  // A reachable target: the TCP of a configuration chosen here, turned
  // about its own z (free under the mask).
  Eigen::VectorXd q_target = Retract(0.4, 0.3, 0.6);
  q_target[Robot().model.DofIndex("panda_joint1")] += 0.5;
  q_target[Robot().model.DofIndex("panda_joint4")] += 0.4;
  Data data(Robot().model);
  ForwardKinematics(Robot().model, data, q_target);
  const Eigen::Isometry3d X_WT =
      data.X_WL[Robot().end_effector] * Eigen::AngleAxisd(0.8, Eigen::Vector3d::UnitZ());
  MotionItemSpec item{.start = Retract(0.0, 0.0, 0.0), .goal_X_WL = X_WT};
  item.axis_mask = {1, 1, 1, 1, 1, 0};
  ASSERT_OK_AND_ASSIGN(const auto answers,
                       client_->PlanMotion(robot_.robot_id(), dofs_, {item}, Options()));
  const PlanAnswer& a = answers.at(0);
  ASSERT_EQ(a.status, v1::SUCCESS) << a.message;
  ASSERT_OK_AND_ASSIGN(const Eigen::Isometry3d X_end, TcpOnServer(a.X.col(a.X.cols() - 1)));
  EXPECT_LT((X_end.translation() - X_WT.translation()).norm(), 1e-3);
  // rx, ry active: the TCP's z axis is the target's; the yaw about it is free.
  const double tilt =
      std::acos(std::clamp(X_end.linear().col(2).dot(X_WT.linear().col(2)), -1.0, 1.0));
  EXPECT_LT(tilt, 0.01);
  ASSERT_OK_AND_ASSIGN(const auto validator, MakeRobotValidator(""));
  const auto report = validate::ValidateTrajectory(*validator->context, a.X, a.dt, StrictChecks());
  EXPECT_TRUE(report.valid) << report.message;
}

TEST_F(MotionRpcTest, GraspGoalEndsAtTheGrasp) {
  ASSERT_OK_AND_ASSIGN(auto object,
                       client_->LoadObject(ProjectFile("configs/objects/wall_cabinet.yaml")));
  ASSERT_OK_AND_ASSIGN(const uint32_t grasp, GraspIndex(object, "front_center"));
  ASSERT_OK_AND_ASSIGN(const ObjectDescription cabinet,
                       LoadObjectConfig(ProjectFile("configs/objects/wall_cabinet.yaml")));
  // The cabinet faces −x, its front 1.1 m from the origin; the robot starts
  // 1.6 m back from it, facing it.
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_WO.translation() = Eigen::Vector3d(1.1, 0.0, 0.9);
  MotionItemSpec item{.start = Retract(-0.5, 0.0, 0.0)};
  item.goal_grasp = MotionGraspSpec{
      .object_id = object.object_id(), .grasp_index = static_cast<int>(grasp), .X_WO = X_WO};
  ASSERT_OK_AND_ASSIGN(const auto answers,
                       client_->PlanMotion(robot_.robot_id(), dofs_, {item}, Options()));
  const PlanAnswer& a = answers.at(0);
  ASSERT_EQ(a.status, v1::SUCCESS) << a.message;
  EXPECT_LT((a.X.col(0) - item.start).cwiseAbs().maxCoeff(), 1e-6);
  // The grasp frame from the object's URDF tree, the robot's TCP convention on it.
  const Grasp& g = cabinet.grasps.at(grasp);
  const auto X_links =
      ::automoma::testing::TreeFk(cabinet.tree, X_WO, cabinet.default_joint_values);
  const Eigen::Isometry3d X_WE = X_links.at(g.link) * g.X_HG * Robot().X_GraspTcp;
  ASSERT_OK_AND_ASSIGN(const Eigen::Isometry3d X_end, TcpOnServer(a.X.col(a.X.cols() - 1)));
  std::cout << "[ info ] grasp: " << a.X.cols() << " samples, TCP off the grasp by "
            << (X_end.translation() - X_WE.translation()).norm() * 1e3 << " mm, "
            << Angle(X_end.linear(), X_WE.linear()) << " rad, " << a.plan_time_s << " s\n";
  EXPECT_LT((X_end.translation() - X_WE.translation()).norm(), 1e-3);
  EXPECT_LT(Angle(X_end.linear(), X_WE.linear()), 0.01);
  // It travelled: the TCP started far from the grasp.
  ASSERT_OK_AND_ASSIGN(const Eigen::Isometry3d X_start, TcpOnServer(a.X.col(0)));
  EXPECT_GT((X_start.translation() - X_WE.translation()).norm(), 0.5);
}

TEST_F(MotionRpcTest, FixedBaseHoldsTheBaseForJointAndPoseGoals) {
  const Eigen::VectorXd start = Retract(0.2, -0.1, 0.3);
  Eigen::VectorXd goal = start;
  goal[Robot().model.DofIndex("panda_joint1")] += 0.7;
  goal[Robot().model.DofIndex("panda_joint2")] += 0.3;
  Eigen::VectorXd posed = start;
  posed[Robot().model.DofIndex("panda_joint1")] -= 0.6;
  posed[Robot().model.DofIndex("panda_joint6")] += 0.3;
  Data data(Robot().model);
  ForwardKinematics(Robot().model, data, posed);
  v1::PlanOptions options = Options();
  options.set_fixed_base(true);
  ASSERT_OK_AND_ASSIGN(
      const auto answers,
      client_->PlanMotion(
          robot_.robot_id(), dofs_,
          {MotionItemSpec{.start = start, .goal_joints = goal},
           MotionItemSpec{.start = start, .goal_X_WL = data.X_WL[Robot().end_effector]}},
          options));
  ASSERT_EQ(answers.size(), 2u);
  for (const PlanAnswer& a : answers) {
    ASSERT_EQ(a.status, v1::SUCCESS) << a.message;
    for (const char* base : {"base_x", "base_y", "base_yaw"}) {
      const int i = Robot().model.DofIndex(base);
      EXPECT_LT((a.X.row(i).array() - start[i]).abs().maxCoeff(), 1e-9) << base;
    }
  }
  EXPECT_LT((answers[0].X.col(answers[0].X.cols() - 1) - goal).cwiseAbs().maxCoeff(), 1e-6);
  ASSERT_OK_AND_ASSIGN(const Eigen::Isometry3d X_end,
                       TcpOnServer(answers[1].X.col(answers[1].X.cols() - 1)));
  EXPECT_LT((X_end.translation() - data.X_WL[Robot().end_effector].translation()).norm(), 1e-3);
  EXPECT_LT(Angle(X_end.linear(), data.X_WL[Robot().end_effector].linear()), 0.01);
}

TEST_F(MotionRpcTest, BadInputIsPreciseAndTheServerStaysHealthy) {
  const Eigen::VectorXd start = Retract(0.0, 0.0, 0.0);
  Eigen::VectorXd goal = start;
  goal[Robot().model.DofIndex("panda_joint1")] += 0.3;
  auto call = [&](const v1::PlanMotionRequest& request) {
    return client_->Call(client_->stub(), &v1::Planner::Stub::PlanMotion, request).status();
  };
  auto expect = [&](auto&& edit, absl::StatusCode code, const std::string& text) {
    v1::PlanMotionRequest request = JointRequest(start, goal);
    edit(request);
    EXPECT_THAT(call(request), StatusIs(code, HasSubstr(text))) << text;
  };
  using absl::StatusCode;
  expect([](auto& r) { r.set_robot_id("robot-nope"); }, StatusCode::kNotFound, "robot-nope");
  expect([](auto& r) { r.clear_items(); }, StatusCode::kInvalidArgument, "at least one item");
  expect([](auto& r) { r.mutable_items(0)->clear_start(); }, StatusCode::kInvalidArgument,
         "items[0].start is missing");
  expect(
      [](auto& r) {
        r.mutable_items(0)->mutable_start()->mutable_names()->RemoveLast();
        r.mutable_items(0)->mutable_start()->mutable_values()->RemoveLast();
      },
      StatusCode::kInvalidArgument, "items[0].start names");
  expect([](auto& r) { r.mutable_items(0)->mutable_goal()->mutable_joints()->set_values(3, NAN); },
         StatusCode::kInvalidArgument, "items[0].goal.joints: value of");
  expect([](auto& r) { r.mutable_items(0)->mutable_goal()->clear_joints(); },
         StatusCode::kInvalidArgument, "items[0].goal has no target");
  expect([](auto& r) { r.mutable_items(0)->clear_goal(); }, StatusCode::kInvalidArgument,
         "items[0].goal is missing");
  expect([](auto& r) { r.mutable_items(0)->mutable_goal()->add_axis_mask(1); },
         StatusCode::kInvalidArgument, "items[0].goal.axis_mask applies to link_pose goals only");
  auto pose_goal = [](v1::PlanMotionRequest& r) {
    v1::FramedPose* p = r.mutable_items(0)->mutable_goal()->mutable_link_pose();
    p->mutable_pose()->mutable_position()->set_x(0.5);
    p->mutable_pose()->mutable_position()->set_z(0.8);
    return p;
  };
  expect([&](auto& r) { pose_goal(r)->set_frame("no_such_link"); }, StatusCode::kInvalidArgument,
         "items[0].goal.link_pose.frame: 'no_such_link' is not a link of robot");
  expect([&](auto& r) { pose_goal(r)->set_parent_frame("base_link"); },
         StatusCode::kInvalidArgument, "items[0].goal.link_pose.parent_frame: 'base_link'");
  expect([&](auto& r) { pose_goal(r)->mutable_pose()->mutable_orientation()->set_w(2.0); },
         StatusCode::kInvalidArgument, "items[0].goal.link_pose.pose.orientation");
  expect([&](auto& r) { pose_goal(r)->clear_pose(); }, StatusCode::kInvalidArgument,
         "items[0].goal.link_pose.pose is missing");
  expect(
      [&](auto& r) {
        pose_goal(r);
        for (double m : {1, 1, 1, 1, 1}) r.mutable_items(0)->mutable_goal()->add_axis_mask(m);
      },
      StatusCode::kInvalidArgument, "items[0].goal.axis_mask has 5 values");
  expect(
      [&](auto& r) {
        pose_goal(r);
        for (double m : {1, 2, 1, 1, 1, 1}) r.mutable_items(0)->mutable_goal()->add_axis_mask(m);
      },
      StatusCode::kInvalidArgument, "items[0].goal.axis_mask[1] is 2");
  expect(
      [&](auto& r) {
        pose_goal(r);
        for (double m : {1, 1, 1, 0, 0, 1}) r.mutable_items(0)->mutable_goal()->add_axis_mask(m);
      },
      StatusCode::kInvalidArgument, "constrains one rotation axis");
  expect([&](auto& r) { r.mutable_items(0)->mutable_initial_trajectory()->set_num_waypoints(5); },
         StatusCode::kInvalidArgument,
         "items[0].initial_trajectory has 5 waypoints; it must have options.num_waypoints = 32");
  expect(
      [&](auto& r) {
        v1::Trajectory* t = r.mutable_items(0)->mutable_initial_trajectory();
        t->set_num_waypoints(32);
        for (const auto& name : dofs_) t->add_joint_names(name);
        t->set_joint_names(0, "nope");
        for (size_t k = 0; k < 32 * dofs_.size(); ++k) t->add_positions(0.0);
      },
      StatusCode::kInvalidArgument, "items[0].initial_trajectory.joint_names: 'nope'");
  auto grasp_goal = [](v1::PlanMotionRequest& r) {
    v1::GraspGoal* g = r.mutable_items(0)->mutable_goal()->mutable_grasp();
    g->set_object_id("object-nope");
    return g;
  };
  expect([&](auto& r) { grasp_goal(r)->clear_object_id(); }, StatusCode::kInvalidArgument,
         "items[0].goal.grasp.object_id is empty");
  expect([&](auto& r) { grasp_goal(r); }, StatusCode::kNotFound, "items[0].goal.grasp.object_id: ");
  expect([&](auto& r) { grasp_goal(r)->set_pre_grasp_distance(-0.1); },
         StatusCode::kInvalidArgument, "items[0].goal.grasp.pre_grasp_distance");
  ASSERT_OK_AND_ASSIGN(auto cabinet,
                       client_->LoadObject(ProjectFile("configs/objects/wall_cabinet.yaml")));
  expect(
      [&](auto& r) {
        v1::GraspGoal* g = grasp_goal(r);
        g->set_object_id(cabinet.object_id());
        g->set_grasp_index(99);
      },
      StatusCode::kInvalidArgument, "items[0].goal.grasp.grasp_index 99 is out of range");
  expect(
      [&](auto& r) {
        v1::GraspGoal* g = grasp_goal(r);
        g->set_object_id(cabinet.object_id());
        g->mutable_object_state()->add_names("no_joint");
        g->mutable_object_state()->add_values(0.1);
      },
      StatusCode::kInvalidArgument, "items[0].goal.grasp.object_state: 'no_joint'");
  expect([](auto& r) { r.mutable_options()->set_scene_id("scene-nope"); }, StatusCode::kNotFound,
         "scene-nope");
  ASSERT_OK_AND_ASSIGN(const std::string scene_id, PillarScene());
  expect(
      [&](auto& r) {
        r.mutable_options()->set_scene_id(scene_id);
        r.mutable_options()->set_object_element("pillar");
      },
      StatusCode::kInvalidArgument, "is only used by grasp goals");
  expect([](auto& r) { r.mutable_options()->set_object_element("pillar"); },
         StatusCode::kInvalidArgument, "needs a scene_id");
  expect([](auto& r) { r.mutable_options()->set_trajopt_seeds(5000); },
         StatusCode::kInvalidArgument, "options.trajopt_seeds 5000 exceeds the limit of 1024");
  expect([](auto& r) { r.mutable_options()->set_geometric_time_budget_s(-1); },
         StatusCode::kInvalidArgument, "options.geometric_time_budget_s");
  expect([](auto& r) { r.mutable_options()->set_num_waypoints(1); }, StatusCode::kInvalidArgument,
         "options.num_waypoints 1");

  // Healthy: it answers, lists PlanMotion, plans, and counted the calls.
  ASSERT_OK_AND_ASSIGN(const v1::ServerInfo info, client_->GetServerInfo());
  EXPECT_THAT(
      std::vector<std::string>(info.implemented_rpcs().begin(), info.implemented_rpcs().end()),
      ::testing::Contains("PlanMotion"));
  ASSERT_OK_AND_ASSIGN(
      const auto answers,
      client_->PlanMotion(robot_.robot_id(), dofs_,
                          {MotionItemSpec{.start = start, .goal_joints = goal}}, Options()));
  EXPECT_EQ(answers.at(0).status, v1::SUCCESS) << answers.at(0).message;
  ASSERT_OK_AND_ASSIGN(std::string body, HttpGet(server_->metrics_address(), "/metrics"));
  EXPECT_GE(MetricValue(body, "automoma_rpc_requests_total",
                        {"method=\"PlanMotion\"", "code=\"INVALID_ARGUMENT\""}),
            20);
  EXPECT_GE(
      MetricValue(body, "automoma_rpc_requests_total", {"method=\"PlanMotion\"", "code=\"OK\""}),
      1);
  EXPECT_GE(MetricValue(body, "automoma_item_outcomes_total",
                        {"rpc=\"PlanMotion\"", "status=\"SUCCESS\""}),
            1);
  EXPECT_GE(MetricValue(body, "automoma_batch_size_count", {"rpc=\"PlanMotion\""}), 1);
}

TEST_F(MotionRpcTest, ContextsAreCachedPerRobotAndScene) {
  const Eigen::VectorXd start = Retract(0.0, 0.0, 0.0);
  Eigen::VectorXd goal = start;
  goal[Robot().model.DofIndex("panda_joint1")] += 0.3;
  for (int round = 0; round < 2; ++round) {
    ASSERT_OK_AND_ASSIGN(
        const auto answers,
        client_->PlanMotion(robot_.robot_id(), dofs_,
                            {MotionItemSpec{.start = start, .goal_joints = goal}}, Options()));
    ASSERT_EQ(answers.at(0).status, v1::SUCCESS) << answers.at(0).message;
  }
  ASSERT_OK_AND_ASSIGN(const auto entries, client_->ListCache("motion_context"));
  int mine = 0;
  for (const CacheEntryInfo& e : entries) {
    if (e.id == robot_.robot_id() + "|") {
      ++mine;
      EXPECT_GE(e.hits, 1u);
      EXPECT_GT(e.bytes, 0u);
    }
  }
  EXPECT_EQ(mine, 1);
  // Evicting the robot drops its contexts. The batch worker lets go of the
  // robot just after the answer is sent: retry while it is still held.
  for (int attempt = 0; attempt < 200; ++attempt) {
    ASSERT_OK_AND_ASSIGN(const EvictResult evicted, client_->Evict({robot_.robot_id()}));
    if (!evicted.evicted.empty()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_OK_AND_ASSIGN(const auto after, client_->ListCache("motion_context"));
  for (const CacheEntryInfo& e : after) EXPECT_NE(e.id, robot_.robot_id() + "|");
}

// ---------------------------------------------------------------- declared spheres

// One sphere per robot link with collision geometry, as a bare sphere file.
std::string OneSpherePerLink(const RobotDescription& robot, double radius, int* count) {
  std::string yaml;
  *count = 0;
  for (const LinkDescription& link : robot.tree.links) {
    if (link.collisions.empty() || robot.model.LinkIndex(link.name) < 0) continue;
    absl::StrAppend(&yaml, link.name, ":\n  - {center: [0, 0, 0], radius: ", radius, "}\n");
    ++*count;
  }
  return yaml;
}

TEST_F(MotionRpcTest, LoadRobotTakesTheRequestSpheres) {
  EXPECT_EQ(robot_.sphere_source(), "fitted");
  EXPECT_GT(robot_.num_spheres(), 0u);
  int count = 0;
  const std::string spheres = OneSpherePerLink(Robot(), 0.05, &count);
  ASSERT_GT(count, 3);
  v1::LoadRobotRequest request;
  request.mutable_config()->set_path(ProjectFile(kRobotYaml));
  request.mutable_collision_spheres()->set_inline_text(spheres);
  ASSERT_OK_AND_ASSIGN(const auto inline_robot,
                       client_->Call(client_->stub(), &v1::Planner::Stub::LoadRobot, request));
  EXPECT_EQ(inline_robot.sphere_source(), "request");
  EXPECT_EQ(inline_robot.num_spheres(), static_cast<uint32_t>(count));
  EXPECT_NE(inline_robot.robot_id(), robot_.robot_id());  // the id hashes the spheres

  // The same spheres from a file inside the asset roots: same count; a file
  // under a cuRobo robot_cfg.kinematics block too.
  const std::string file = (Dir().path() / "spheres.yaml").string();
  std::ofstream(file) << spheres;
  request.mutable_collision_spheres()->set_path(file);
  ASSERT_OK_AND_ASSIGN(const auto from_file,
                       client_->Call(client_->stub(), &v1::Planner::Stub::LoadRobot, request));
  EXPECT_EQ(from_file.sphere_source(), "request");
  EXPECT_EQ(from_file.num_spheres(), static_cast<uint32_t>(count));
  const std::string curobo = (Dir().path() / "robot_cfg.yml").string();
  std::ofstream(curobo) << "robot_cfg:\n  kinematics:\n    collision_spheres: " << file << "\n";
  request.mutable_collision_spheres()->set_path(curobo);
  ASSERT_OK_AND_ASSIGN(const auto from_curobo,
                       client_->Call(client_->stub(), &v1::Planner::Stub::LoadRobot, request));
  EXPECT_EQ(from_curobo.num_spheres(), static_cast<uint32_t>(count));
  EXPECT_NE(from_curobo.robot_id(), from_file.robot_id());

  // Refusals: a malformed entry names its line, a link the robot lacks is
  // named, a file outside the asset roots is PERMISSION_DENIED.
  request.mutable_collision_spheres()->set_inline_text(
      "panda_link1:\n  - {center: [0, 0, 0], radius: 0.05}\n  - {center: [0, 0], radius: 0.05}\n");
  EXPECT_THAT(client_->Call(client_->stub(), &v1::Planner::Stub::LoadRobot, request).status(),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       ::testing::AllOf(HasSubstr(":3:"), HasSubstr("panda_link1[1].center"))));
  request.mutable_collision_spheres()->set_inline_text(
      "no_such_link:\n  - {center: [0, 0, 0], radius: 0.05}\n");
  EXPECT_THAT(client_->Call(client_->stub(), &v1::Planner::Stub::LoadRobot, request).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("'no_such_link'")));
  request.mutable_collision_spheres()->set_inline_text("panda_link1: []\n");
  EXPECT_THAT(client_->Call(client_->stub(), &v1::Planner::Stub::LoadRobot, request).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("declares no spheres")));
  ::automoma::testing::TempDir outside("outside_roots");
  std::ofstream((outside.path() / "s.yaml").string()) << spheres;
  request.mutable_collision_spheres()->set_path((outside.path() / "s.yaml").string());
  EXPECT_THAT(client_->Call(client_->stub(), &v1::Planner::Stub::LoadRobot, request).status(),
              StatusIs(absl::StatusCode::kPermissionDenied, ::testing::_));
  // A cuRobo YAML inside the roots naming a sphere file outside them: refused too.
  std::ofstream(curobo) << "robot_cfg:\n  kinematics:\n    collision_spheres: "
                        << (outside.path() / "s.yaml").string() << "\n";
  request.mutable_collision_spheres()->set_path(curobo);
  EXPECT_THAT(client_->Call(client_->stub(), &v1::Planner::Stub::LoadRobot, request).status(),
              StatusIs(absl::StatusCode::kPermissionDenied, ::testing::_));
  ASSERT_OK(client_->GetServerInfo().status());
}

// The declared spheres reach every context built for the robot: a robot
// whose base link carries a 3 m sphere reaches, in the sphere model, a box
// about 2 m away, while its exact geometry is nowhere near it.
TEST_F(MotionRpcTest, DeclaredSpheresAreTheOnesContextsUse) {
  const char* const kFarBox = R"(name: far_box
bounds: {min: [-2.5, -2.5, -0.05], max: [2.5, 2.5, 2.0]}
elements:
  - {name: floor, type: box, size: [5.0, 5.0, 0.05], xyz: [0, 0, -0.025], tags: [floor]}
  - {name: far_box, type: box, size: [0.3, 0.3, 0.3], xyz: [1.9, -1.1, 0.15]}
)";
  ASSERT_OK_AND_ASSIGN(auto scene, client_->LoadScene(InlineAsset{kFarBox}, 0.05));
  v1::LoadRobotRequest request;
  request.mutable_config()->set_path(ProjectFile(kRobotYaml));
  request.mutable_collision_spheres()->set_inline_text(
      absl::StrCat(Robot().base_link, ":\n  - {center: [0, 0, 0.3], radius: 3.0}\n"));
  ASSERT_OK_AND_ASSIGN(const auto giant,
                       client_->Call(client_->stub(), &v1::Planner::Stub::LoadRobot, request));
  const Eigen::VectorXd start = Retract(0.0, 0.0, 0.0);
  Eigen::VectorXd goal = start;
  goal[Robot().model.DofIndex("panda_joint1")] += 0.3;
  v1::PlanOptions options = Options();
  options.set_scene_id(scene.scene_id());
  ASSERT_OK_AND_ASSIGN(
      const auto fitted,
      client_->PlanMotion(robot_.robot_id(), dofs_,
                          {MotionItemSpec{.start = start, .goal_joints = goal}}, options));
  ASSERT_EQ(fitted.at(0).status, v1::SUCCESS) << fitted.at(0).message;
  EXPECT_FALSE(fitted.at(0).start_exact_override);
  EXPECT_FALSE(fitted.at(0).goal_exact_override);
  ASSERT_OK_AND_ASSIGN(
      const auto declared,
      client_->PlanMotion(giant.robot_id(), dofs_,
                          {MotionItemSpec{.start = start, .goal_joints = goal}}, options));
  // The sphere model rejects the start and the goal, the exact checker accepts them.
  EXPECT_TRUE(declared.at(0).start_exact_override) << declared.at(0).message;
  EXPECT_TRUE(declared.at(0).goal_exact_override) << declared.at(0).message;

  // Plan on a VKC of that robot: its IK starts are filtered by the sphere
  // model, which now rejects every one.
  int grasp = -1;
  ASSERT_OK_AND_ASSIGN(auto object,
                       client_->LoadObject(ProjectFile("configs/objects/wall_cabinet.yaml")));
  ASSERT_OK_AND_ASSIGN(grasp, GraspIndex(object, "front_center"));
  auto door_plan = [&](const std::string& robot_id) -> absl::StatusOr<v1::PlanResult> {
    VkcSpec spec{.robot_id = robot_id, .object_id = object.object_id()};
    spec.grasp_index = static_cast<uint32_t>(grasp);
    spec.X_WO.translation() = Eigen::Vector3d(1.1, 0, 0.9);
    AUTOMOMA_ASSIGN_OR_RETURN(const VkcInfo vkc, client_->BuildVkc(spec));
    v1::PlanRequest plan;
    plan.set_vkc_id(vkc.vkc_id);
    auto* item = plan.add_items();
    item->mutable_start_object()->add_names("door_joint");
    item->mutable_start_object()->add_values(0.0);
    item->mutable_goal_object()->add_names("door_joint");
    item->mutable_goal_object()->add_values(0.6);
    *plan.mutable_options() = options;  // the far box's scene
    AUTOMOMA_ASSIGN_OR_RETURN(auto response,
                              client_->Call(client_->stub(), &v1::Planner::Stub::Plan, plan));
    return response.results(0);
  };
  ASSERT_OK_AND_ASSIGN(const v1::PlanResult with_fitted, door_plan(robot_.robot_id()));
  EXPECT_EQ(with_fitted.status(), v1::SUCCESS) << with_fitted.message();
  ASSERT_OK_AND_ASSIGN(const v1::PlanResult with_giant, door_plan(giant.robot_id()));
  EXPECT_EQ(with_giant.status(), v1::IK_FAIL) << with_giant.message();
}

// The shared cuRobo Franka: the config's cuRobo YAML declares the spheres.
TEST_F(MotionRpcTest, CuroboYamlSpheresAreTheDefault) {
  SKIP_WITHOUT_SHARED_ASSETS();
  const std::string curobo = std::filesystem::path(::automoma::testing::SharedAsset(
                                                       "franka_panda_curobo/franka_curobo_v2.yml"))
                                 .lexically_normal()
                                 .string();
  const std::string config = (Dir().path() / "franka.yaml").string();
  std::ofstream(config) << "name: franka\nurdf: "
                        << ::automoma::testing::SharedAsset("franka_panda_curobo/franka_panda.urdf")
                        << "\nend_effector_link: panda_hand\nmissing_meshes: warn  # the shared "
                           "assets ship no visual meshes\ncurobo: {file: "
                        << curobo << "}\n";
  ASSERT_OK_AND_ASSIGN(const auto franka, client_->LoadRobot(config));
  EXPECT_EQ(franka.sphere_source(), "curobo:" + curobo);
  // The YAML's spheres on the robot's links (its attached_object placeholder
  // is not one); every link with collision geometry has some, so none is fitted.
  ASSERT_OK_AND_ASSIGN(const RobotDescription robot, LoadRobotConfig(config));
  ASSERT_OK_AND_ASSIGN(const collision::SphereConfig declared,
                       collision::ReadCuroboSphereConfig(curobo));
  int on_robot = 0;
  for (const auto& [link, spheres] : declared.spheres) {
    if (robot.model.LinkIndex(link) >= 0) on_robot += static_cast<int>(spheres.size());
  }
  for (const LinkDescription& link : robot.tree.links) {
    if (link.collisions.empty() || robot.model.LinkIndex(link.name) < 0) continue;
    ASSERT_TRUE(declared.spheres.contains(link.name) && !declared.spheres.at(link.name).empty())
        << link.name;
  }
  EXPECT_EQ(franka.num_spheres(), static_cast<uint32_t>(on_robot));
  // Its own id: the same config with request spheres differs.
  v1::LoadRobotRequest request;
  request.mutable_config()->set_path(config);
  request.mutable_collision_spheres()->set_path(curobo);
  ASSERT_OK_AND_ASSIGN(const auto requested,
                       client_->Call(client_->stub(), &v1::Planner::Stub::LoadRobot, request));
  EXPECT_EQ(requested.sphere_source(), "request");
  EXPECT_EQ(requested.num_spheres(), franka.num_spheres());
  EXPECT_NE(requested.robot_id(), franka.robot_id());
}

}  // namespace
}  // namespace automoma
