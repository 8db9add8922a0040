// Plan and Validate over a real socket against the real server binary: the
// answers equal PlanTasks / ValidateTrajectory run in-process on the same VKC,
// the returned trajectory keeps the chain closed (checked independently with
// the VKC's own chain residual), bad input gets precise codes.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>
#include <thread>
#include <tuple>

#include "client/client.h"
#include "client/http_get.h"
#include "engine/common/status_macros.h"
#include "engine/kinematics/robot.h"
#include "engine/objects/object_config.h"
#include "engine/tasks/planner.h"
#include "engine/validate/validator.h"
#include "engine/vkc/chain_constraint.h"
#include "engine/vkc/vkc.h"
#include "tests/common/assets.h"
#include "tests/common/status_matchers.h"
#include "tests/common/vkc_tasks.h"
#include "tests/service/rpc_fixture.h"
#include "tests/service/server_process.h"

namespace automoma {
namespace {

using ::automoma::testing::BuildObjectVkc;
using ::automoma::testing::LoadDoorVkc;
using ::automoma::testing::ProjectFile;
using ::automoma::testing::ServerProcess;
using ::automoma::testing::StatusIs;
using ::testing::HasSubstr;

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

// An independent decoding of the wire trajectory (the reference the typed
// client is compared with); inputs are encoded with the client's TrajectoryToWire.
Eigen::MatrixXd FromWire(const v1::Trajectory& t) {
  const int n = t.joint_names_size();
  Eigen::MatrixXd X(n, t.num_waypoints());
  for (uint32_t k = 0; k < t.num_waypoints(); ++k) {
    for (int i = 0; i < n; ++i) X(i, k) = t.positions(k * n + i);
  }
  return X;
}

class PlanRpcTest : public ::automoma::testing::SharedServerTest<PlanRpcTest> {
 public:
  static std::vector<std::string> ServerArgs() {
    return {"--config", ProjectFile("configs/server.yaml"), "--max-batch", "16", "--threads", "2"};
  }
  static constexpr double kDeadlineS = 120;

 protected:
  void SetUp() override {
    SharedServerTest::SetUp();
    if (HasFatalFailure()) return;
    ASSERT_OK_AND_ASSIGN(vkc_wire_, LoadDoorVkc(*client_, grasp_));
    dofs_.assign(vkc_wire_.dof_names().begin(), vkc_wire_.dof_names().end());

    // The same VKC in-process, as ServerCore::BuildVkc builds it.
    ASSERT_OK_AND_ASSIGN(RobotConfig config,
                         ReadRobotConfigFile(ProjectFile("configs/robots/summit_franka.yaml")));
    ASSERT_OK_AND_ASSIGN(robot_, AssembleRobot(config));
    ASSERT_OK_AND_ASSIGN(object_,
                         LoadObjectConfig(ProjectFile("configs/objects/wall_cabinet.yaml")));
    Eigen::Isometry3d X_W_root = Eigen::Isometry3d::Identity();
    X_W_root.translation() = Eigen::Vector3d(1.1, 0, 0.9);
    ASSERT_OK_AND_ASSIGN(
        Vkc vkc, BuildObjectVkc(robot_, object_, object_.grasps[grasp_], {.X_W_root = X_W_root}));
    vkc_ = std::make_shared<const Vkc>(std::move(vkc));
    ASSERT_EQ(vkc_->model.dof_names, dofs_);
    joint_ = object_.task_joints.at(0);
  }

  v1::PlanRequest DoorRequest(double from, double to) const {
    v1::PlanRequest request;
    request.set_vkc_id(vkc_wire_.vkc_id());
    auto* item = request.add_items();
    item->mutable_start_object()->add_names(joint_);
    item->mutable_start_object()->add_values(from);
    item->mutable_goal_object()->add_names(joint_);
    item->mutable_goal_object()->add_values(to);
    auto* o = request.mutable_options();
    o->set_num_seeds(32);
    o->set_random_seed(7);
    o->set_time_budget_s(60);
    o->mutable_validation()->set_strict(true);
    o->mutable_validation()->set_check_collision(true);
    o->mutable_validation()->set_check_limits(true);
    return request;
  }
  tasks::PlanOptions DoorOptions() const {  // what the server makes of DoorRequest's options
    tasks::PlanOptions o;
    o.ik_seeds = 32;
    o.random_seed = 7;
    o.time_budget_s = 60;
    o.validation = validate::ValidationOptions::Strict();
    o.validation.check_collision = true;
    o.validation.check_limits = true;
    return o;
  }

  v1::BuildVkcResponse vkc_wire_;
  std::vector<std::string> dofs_;
  RobotDescription robot_;
  ObjectDescription object_;
  std::shared_ptr<const Vkc> vkc_;
  std::string joint_;
  int grasp_ = -1;
};

TEST_F(PlanRpcTest, DoorPlanEqualsInProcessPlanTasksAndKeepsTheChainClosed) {
  ASSERT_OK_AND_ASSIGN(auto response, client_->Call(client_->stub(), &v1::Planner::Stub::Plan,
                                                    DoorRequest(0.0, 1.2)));
  ASSERT_EQ(response.results_size(), 1);
  const v1::PlanResult& wire = response.results(0);
  ASSERT_EQ(wire.status(), v1::SUCCESS) << wire.message();
  EXPECT_EQ(wire.validation().verdict(), v1::SUCCESS);

  ASSERT_OK_AND_ASSIGN(auto context, tasks::BuildPlanningContext(vkc_, robot_, nullptr, ""));
  tasks::PlanItem item;
  ASSERT_OK_AND_ASSIGN(item.start_object, ObjectValuesToVkc(*vkc_, {{joint_, 0.0}}));
  ASSERT_OK_AND_ASSIGN(item.goal_object, ObjectValuesToVkc(*vkc_, {{joint_, 1.2}}));
  ASSERT_OK_AND_ASSIGN(auto local, tasks::PlanTasks(*context, {&item, 1}, DoorOptions()));
  ASSERT_EQ(local[0].status, tasks::PlanStatus::kSuccess);
  ASSERT_TRUE(local[0].timed.has_value());
  const Eigen::MatrixXd& expected =
      local[0].timed->samples.cols() > 0 ? local[0].timed->samples : local[0].timed->waypoints;
  const Eigen::MatrixXd X = FromWire(wire.trajectory());
  ASSERT_EQ(X.rows(), expected.rows());
  ASSERT_EQ(X.cols(), expected.cols());
  EXPECT_LT((X - expected).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_DOUBLE_EQ(wire.validation().max_position_drift(), local[0].validation.max_position_drift);
  EXPECT_DOUBLE_EQ(wire.validation().max_grasp_position_drift(),
                   local[0].validation.max_grasp_position_drift);
  EXPECT_DOUBLE_EQ(wire.validation().max_grasp_rotation_drift(),
                   local[0].validation.max_grasp_rotation_drift);
  // Closed at the grasp far inside the 1 mm threshold (IK answers, waypoints and samples are polished).
  EXPECT_LT(wire.validation().max_grasp_position_drift(), 1e-6);

  // Independent: the chain stays closed along the trajectory and the door ends at 1.2 rad.
  ChainWorkspace ws(*vkc_);
  Eigen::VectorXd residual(vkc_->num_residuals());
  for (int k = 0; k < X.cols(); ++k) {
    ChainResidual(*vkc_, ws, X.col(k), residual);
    EXPECT_LT(residual.norm(), 0.02) << "waypoint " << k;
  }
  ASSERT_OK_AND_ASSIGN(auto end,
                       VkcToObjectValues(*vkc_, X.col(X.cols() - 1).tail(vkc_->num_object_dofs)));
  EXPECT_NEAR(end.at(joint_), 1.2, 1e-6);

  ASSERT_OK_AND_ASSIGN(std::string body, HttpGet(server_->metrics_address(), "/metrics"));
  EXPECT_GE(MetricValue(body, "automoma_valid_trajectories_total", {}), 1);
  EXPECT_GE(
      MetricValue(body, "automoma_item_outcomes_total", {"rpc=\"Plan\"", "status=\"SUCCESS\""}), 1);
  EXPECT_GE(MetricValue(body, "automoma_batch_size_count", {"rpc=\"Plan\""}), 1);
}

TEST_F(PlanRpcTest, ValidateEqualsTheInProcessValidator) {
  ASSERT_OK_AND_ASSIGN(auto planned, client_->Call(client_->stub(), &v1::Planner::Stub::Plan,
                                                   DoorRequest(0.0, 0.8)));
  ASSERT_EQ(planned.results(0).status(), v1::SUCCESS) << planned.results(0).message();
  const v1::Trajectory& good = planned.results(0).trajectory();
  Eigen::MatrixXd bad = FromWire(good);
  const int k = static_cast<int>(bad.cols()) / 2;
  bad(vkc_->num_base_dofs + 1, k) += 0.2;  // an arm joint: the chain opens at waypoint k
  Eigen::MatrixXd limit = FromWire(good);
  const int joint = vkc_->num_base_dofs + 3;
  limit(joint, 0) = vkc_->model.upper[joint] + 0.3;  // waypoint 0: before any velocity check

  // Drift only (limits off: the jump at k also breaks the velocity limit at k − 1).
  v1::ValidateRequest drift;
  drift.set_vkc_id(vkc_wire_.vkc_id());
  *drift.add_trajectories() = good;
  *drift.add_trajectories() = TrajectoryToWire(bad, good.dt(), dofs_);
  ASSERT_OK_AND_ASSIGN(auto drift_reports,
                       client_->Call(client_->stub(), &v1::Planner::Stub::Validate, drift));
  ASSERT_EQ(drift_reports.reports_size(), 2);
  EXPECT_EQ(drift_reports.reports(0).verdict(), v1::SUCCESS) << drift_reports.reports(0).message();
  EXPECT_EQ(drift_reports.reports(0).first_violation_waypoint(), -1);
  EXPECT_EQ(drift_reports.reports(1).verdict(), v1::CONSTRAINT_VIOLATED);
  EXPECT_EQ(drift_reports.reports(1).first_violation_waypoint(), k);

  // Everything on: the planned trajectory passes, the limit breach is found.
  v1::ValidateRequest full;
  full.set_vkc_id(vkc_wire_.vkc_id());
  *full.add_trajectories() = good;
  *full.add_trajectories() = TrajectoryToWire(limit, good.dt(), dofs_);
  full.mutable_options()->set_check_limits(true);
  full.mutable_options()->set_check_collision(true);
  ASSERT_OK_AND_ASSIGN(auto full_reports,
                       client_->Call(client_->stub(), &v1::Planner::Stub::Validate, full));
  ASSERT_EQ(full_reports.reports_size(), 2);
  EXPECT_EQ(full_reports.reports(0).verdict(), v1::SUCCESS) << full_reports.reports(0).message();
  EXPECT_EQ(full_reports.reports(1).verdict(), v1::JOINT_LIMIT_VIOLATED);
  EXPECT_EQ(full_reports.reports(1).first_violation_waypoint(), 0);
  EXPECT_NEAR(full_reports.reports(1).violation_magnitude(), 0.3, 1e-5);

  // The in-process validator gives the same reports.
  ASSERT_OK_AND_ASSIGN(auto context, validate::MakeValidationContext(*vkc_, &robot_, nullptr));
  validate::ValidationOptions drift_only;
  drift_only.check_limits = false;
  drift_only.check_collision = false;
  const validate::ValidationOptions all;
  const std::vector<std::tuple<Eigen::MatrixXd, validate::ValidationOptions, v1::ValidationReport>>
      checks = {{FromWire(good), drift_only, drift_reports.reports(0)},
                {bad, drift_only, drift_reports.reports(1)},
                {FromWire(good), all, full_reports.reports(0)},
                {limit, all, full_reports.reports(1)}};
  for (size_t t = 0; t < checks.size(); ++t) {
    SCOPED_TRACE(t);
    const auto& [X, options, wire] = checks[t];
    const validate::ValidationReport local =
        validate::ValidateTrajectory(context, X, good.dt(), options);
    EXPECT_EQ(wire.verdict() == v1::SUCCESS, local.valid);
    EXPECT_EQ(wire.violation_magnitude(), local.magnitude);
    EXPECT_EQ(wire.max_position_drift(), local.max_position_drift);
    EXPECT_EQ(wire.max_rotation_drift(), local.max_rotation_drift);
    EXPECT_EQ(wire.max_grasp_position_drift(), local.max_grasp_position_drift);
    EXPECT_EQ(wire.max_grasp_rotation_drift(), local.max_grasp_rotation_drift);
    EXPECT_EQ(wire.message(), local.message);
  }
}

struct BadCall {
  std::string name;
  std::function<absl::Status(Client&)> call;
  absl::StatusCode code;
  std::string message;
};

TEST_F(PlanRpcTest, BadPlanAndValidateInputGetPreciseErrors) {
  auto plan = [this](std::function<void(v1::PlanRequest&)> edit) {
    return [this, edit](Client& c) {
      v1::PlanRequest r = DoorRequest(0.0, 0.5);
      edit(r);
      return c.Call(c.stub(), &v1::Planner::Stub::Plan, r).status();
    };
  };
  Eigen::MatrixXd still(dofs_.size(), 3);
  still.setZero();
  const v1::Trajectory trajectory = TrajectoryToWire(still, 0.1, dofs_);
  auto validate = [this, trajectory](std::function<void(v1::ValidateRequest&)> edit) {
    return [this, edit, trajectory](Client& c) {
      v1::ValidateRequest r;
      r.set_vkc_id(vkc_wire_.vkc_id());
      *r.add_trajectories() = trajectory;
      edit(r);
      return c.Call(c.stub(), &v1::Planner::Stub::Validate, r).status();
    };
  };
  using Code = absl::StatusCode;
  const std::vector<BadCall> cases = {
      {"plan: no items", plan([](auto& r) { r.clear_items(); }), Code::kInvalidArgument,
       "at least one item"},
      {"plan: unknown vkc", plan([](auto& r) { r.set_vkc_id("vkc-nothing"); }), Code::kNotFound,
       "unknown vkc id"},
      {"plan: unknown scene",
       plan([](auto& r) { r.mutable_options()->set_scene_id("scene-nothing"); }), Code::kNotFound,
       "unknown scene id"},
      {"plan: element without scene",
       plan([](auto& r) { r.mutable_options()->set_object_element("wall_cabinet"); }),
       Code::kInvalidArgument, "needs a scene_id"},
      {"plan: no start", plan([](auto& r) { r.mutable_items(0)->clear_start_object(); }),
       Code::kInvalidArgument, "items[0] has no start"},
      {"plan: no goal", plan([](auto& r) { r.mutable_items(0)->clear_goal_object(); }),
       Code::kInvalidArgument, "items[0] has no goal"},
      {"plan: goal beyond limits",
       plan([](auto& r) { r.mutable_items(0)->mutable_goal_object()->set_values(0, 9.0); }),
       Code::kInvalidArgument, "items[0].goal_object"},
      {"plan: nan start", plan([](auto& r) {
         r.mutable_items(0)->mutable_start_object()->set_values(0, std::nan(""));
       }),
       Code::kInvalidArgument, "is not finite"},
      {"plan: short start state", plan([this](auto& r) {
         auto* s = r.mutable_items(0)->mutable_start_state();
         for (size_t i = 0; i + 1 < dofs_.size(); ++i) {
           s->add_names(dofs_[i]);
           s->add_values(0);
         }
       }),
       Code::kInvalidArgument, "items[0].start_state names 10 joints but the model has 11 DoF"},
      {"plan: relocation",
       plan([](auto& r) { r.mutable_items(0)->mutable_goal_object_pose()->set_frame("x"); }),
       Code::kInvalidArgument, "goal_object_pose needs a VKC built with constraint planar or free"},
      {"plan: bad dt", plan([](auto& r) { r.mutable_options()->set_dt(-0.1); }),
       Code::kInvalidArgument, "options.dt"},
      {"plan: bad waypoints", plan([](auto& r) { r.mutable_options()->set_num_waypoints(1); }),
       Code::kInvalidArgument, "num_waypoints 1 is outside [2, 1024]"},
      {"plan: bad drift tolerance",
       plan([](auto& r) { r.mutable_options()->mutable_validation()->set_max_position_drift(-1); }),
       Code::kInvalidArgument, "options.validation.max_position_drift must be positive"},
      {"plan: oversize batch", plan([](auto& r) {
         for (int i = 0; i < 16; ++i) *r.add_items() = r.items(0);
       }),
       Code::kResourceExhausted, "17 items exceed the server's max_batch_size of 16"},
      {"validate: no trajectories", validate([](auto& r) { r.clear_trajectories(); }),
       Code::kInvalidArgument, "at least one trajectory"},
      {"validate: unknown vkc", validate([](auto& r) { r.set_vkc_id("vkc-nothing"); }),
       Code::kNotFound, "unknown vkc id"},
      {"validate: positions size",
       validate([](auto& r) { r.mutable_trajectories(0)->add_positions(0); }),
       Code::kInvalidArgument,
       "trajectories[0].positions has 34 values; expected 3 waypoints × 11 joints = 33"},
      {"validate: nan",
       validate([](auto& r) { r.mutable_trajectories(0)->set_positions(13, std::nan("")); }),
       Code::kInvalidArgument, "waypoint 1, joint"},
      {"validate: zero dt", validate([](auto& r) { r.mutable_trajectories(0)->set_dt(0); }),
       Code::kInvalidArgument, "trajectories[0].dt must be positive"},
      {"validate: unknown joint",
       validate([](auto& r) { r.mutable_trajectories(0)->set_joint_names(2, "elbow"); }),
       Code::kInvalidArgument, "'elbow' is not a DoF"},
      {"validate: duplicate joint",
       validate([this](auto& r) { r.mutable_trajectories(0)->set_joint_names(2, dofs_[1]); }),
       Code::kInvalidArgument, "is named twice"},
      {"validate: no waypoints",
       validate([](auto& r) { r.mutable_trajectories(0)->set_num_waypoints(0); }),
       Code::kInvalidArgument, "num_waypoints is 0"},
      {"validate: bad tolerance",
       validate([](auto& r) { r.mutable_options()->set_max_rotation_drift(std::nan("")); }),
       Code::kInvalidArgument, "options.max_rotation_drift"},
      {"validate: unknown scene", validate([](auto& r) { r.set_scene_id("scene-nothing"); }),
       Code::kNotFound, "unknown scene id"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    EXPECT_THAT(c.call(*client_), StatusIs(c.code, HasSubstr(c.message)));
  }
  ASSERT_OK_AND_ASSIGN(HealthState health, client_->CheckHealth());
  EXPECT_EQ(health, HealthState::kServing);
}

TEST_F(PlanRpcTest, DeadlineStopsPlanningAndTheNextCallIsServed) {
  v1::PlanRequest request = DoorRequest(0.0, 1.2);
  for (int i = 0; i < 15; ++i) *request.add_items() = request.items(0);  // seconds of work
  Client hurried(
      ClientOptions{.address = server_->grpc_address(), .deadline_s = 0.1, .max_attempts = 1});
  EXPECT_THAT(hurried.Call(hurried.stub(), &v1::Planner::Stub::Plan, request),
              StatusIs(absl::StatusCode::kDeadlineExceeded, ::testing::_));
  // The work stops: the workers go idle well before the 16 items (seconds of
  // planning on one worker) could have finished.
  double busy = -1;
  for (int i = 0; i < 30 && busy != 0; ++i) {
    ASSERT_OK_AND_ASSIGN(std::string body, HttpGet(server_->metrics_address(), "/metrics"));
    busy = MetricValue(body, "automoma_busy_workers", {"rpc=\"Plan\""});
    if (busy != 0) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  EXPECT_EQ(busy, 0);
  ASSERT_OK_AND_ASSIGN(
      auto next, client_->Call(client_->stub(), &v1::Planner::Stub::Plan, DoorRequest(0.0, 0.3)));
  EXPECT_EQ(next.results(0).status(), v1::SUCCESS) << next.results(0).message();
}

TEST_F(PlanRpcTest, TypedClientPlanAndValidateMatchTheWire) {
  const v1::PlanRequest request = DoorRequest(0.0, 0.6);
  ASSERT_OK_AND_ASSIGN(auto wire,
                       client_->Call(client_->stub(), &v1::Planner::Stub::Plan, request));
  ASSERT_OK_AND_ASSIGN(
      auto typed, client_->Plan(vkc_wire_.vkc_id(), dofs_,
                                {{.start_object = {{joint_, 0.0}}, .goal_object = {{joint_, 0.6}}}},
                                request.options()));
  ASSERT_EQ(typed.size(), 1u);
  EXPECT_EQ(typed[0].status, wire.results(0).status());
  EXPECT_EQ(typed[0].dt, wire.results(0).trajectory().dt());
  const Eigen::MatrixXd X = FromWire(wire.results(0).trajectory());
  ASSERT_EQ(typed[0].X.rows(), X.rows());
  ASSERT_EQ(typed[0].X.cols(), X.cols());
  EXPECT_EQ((typed[0].X - X).cwiseAbs().maxCoeff(), 0.0);
  v1::ValidationOptions options;
  options.set_check_limits(true);
  ASSERT_OK_AND_ASSIGN(auto reports, client_->Validate(vkc_wire_.vkc_id(), dofs_,
                                                       {{typed[0].X, typed[0].dt}}, options));
  ASSERT_EQ(reports.size(), 1u);
  EXPECT_EQ(reports[0].verdict(), v1::SUCCESS) << reports[0].message();
  // A state of the wrong size is refused before anything is sent.
  EXPECT_THAT(
      client_->Plan(vkc_wire_.vkc_id(), dofs_,
                    {{.start_state = Eigen::VectorXd::Zero(3), .goal_object = {{joint_, 0.6}}}}),
      StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("items[0].start_state has 3 values")));
}

// Calls merged into one batch by the dynamic batcher plan exactly as they
// would alone: randomness is keyed by each item's place in its own call
// (PlanItem::stream_index), not by its place in the merged batch.
TEST_F(PlanRpcTest, CallsMergedIntoOneBatchPlanAsTheyWouldAlone) {
  // One worker and a long batch wait, so concurrent calls share a batch.
  ServerProcess batching({"--config", ProjectFile("configs/server.yaml"), "--max-batch", "16",
                          "--threads", "1", "--batch-wait-us", "400000"});
  ASSERT_TRUE(batching.started()) << batching.error();
  Client client(ClientOptions{.address = batching.grpc_address(), .deadline_s = 120});
  int grasp = -1;
  ASSERT_OK_AND_ASSIGN(auto vkc, LoadDoorVkc(client, grasp));
  ASSERT_EQ(vkc.vkc_id(), vkc_wire_.vkc_id());  // content hashes: same VKC, same id

  // Call 0 has two items (door to 1.2 and to 0.5), call 1 one (to 0.8).
  std::vector<v1::PlanRequest> requests = {DoorRequest(0.0, 1.2), DoorRequest(0.0, 0.8)};
  *requests[0].add_items() = DoorRequest(0.0, 0.5).items(0);
  const std::vector<std::vector<std::pair<double, double>>> spans = {{{0.0, 1.2}, {0.0, 0.5}},
                                                                     {{0.0, 0.8}}};
  auto answers = client.CallInFlight(client.stub(), &v1::Planner::Stub::Plan, requests, 2);

  ASSERT_OK_AND_ASSIGN(std::string body, HttpGet(batching.metrics_address(), "/metrics"));
  const double batches = MetricValue(body, "automoma_batch_size_count", {"rpc=\"Plan\""});
  const double batched_items = MetricValue(body, "automoma_batch_size_sum", {"rpc=\"Plan\""});
  EXPECT_LT(batches, batched_items)
      << "no batch held items of both calls; the test did not exercise merging";

  ASSERT_OK_AND_ASSIGN(auto context, tasks::BuildPlanningContext(vkc_, robot_, nullptr, ""));
  for (size_t c = 0; c < requests.size(); ++c) {
    ASSERT_TRUE(answers[c].ok()) << answers[c].status();
    ASSERT_EQ(answers[c]->results_size(), static_cast<int>(spans[c].size()));
    std::vector<tasks::PlanItem> items(spans[c].size());
    for (size_t i = 0; i < items.size(); ++i) {
      ASSERT_OK_AND_ASSIGN(items[i].start_object,
                           ObjectValuesToVkc(*vkc_, {{joint_, spans[c][i].first}}));
      ASSERT_OK_AND_ASSIGN(items[i].goal_object,
                           ObjectValuesToVkc(*vkc_, {{joint_, spans[c][i].second}}));
    }
    ASSERT_OK_AND_ASSIGN(auto alone, tasks::PlanTasks(*context, items, DoorOptions()));
    // Not vacuous: the same items at other stream indices (where a merged
    // batch would put them without PlanItem::stream_index) plan differently.
    std::vector<tasks::PlanItem> shifted = items;
    for (size_t i = 0; i < shifted.size(); ++i) shifted[i].stream_index = static_cast<int>(i) + 1;
    ASSERT_OK_AND_ASSIGN(auto moved, tasks::PlanTasks(*context, shifted, DoorOptions()));
    for (size_t i = 0; i < items.size(); ++i) {
      EXPECT_GT((moved[i].waypoints - alone[i].waypoints).cwiseAbs().maxCoeff(), 1e-6)
          << "call " << c << " item " << i;
    }
    for (size_t i = 0; i < items.size(); ++i) {
      const v1::PlanResult& wire = answers[c]->results(static_cast<int>(i));
      ASSERT_EQ(wire.status(), v1::SUCCESS)
          << "call " << c << " item " << i << ": " << wire.message();
      ASSERT_EQ(alone[i].status, tasks::PlanStatus::kSuccess);
      const Eigen::MatrixXd& expected =
          alone[i].timed->samples.cols() > 0 ? alone[i].timed->samples : alone[i].timed->waypoints;
      const Eigen::MatrixXd X = FromWire(wire.trajectory());
      ASSERT_EQ(X.cols(), expected.cols()) << "call " << c << " item " << i;
      EXPECT_LT((X - expected).cwiseAbs().maxCoeff(), 1e-12) << "call " << c << " item " << i;
    }
  }
}

// A planar push over the wire (typed client): BuildVkc takes the chair's
// declared constraint (planar), the item has only goal_object_pose (the
// chair starts at the VKC's placement), the answer equals PlanTasks
// in-process, and the chair ends at the goal (FK of the VKC).
TEST_F(PlanRpcTest, ChairPushWithAnObjectPoseGoalEqualsInProcessPlanTasks) {
  ASSERT_OK_AND_ASSIGN(auto robot,
                       client_->LoadRobot(ProjectFile("configs/robots/summit_franka.yaml")));
  ASSERT_OK_AND_ASSIGN(auto chair, client_->LoadObject(ProjectFile("configs/objects/chair.yaml")));
  VkcSpec spec;
  spec.robot_id = robot.robot_id();
  spec.object_id = chair.object_id();
  spec.X_WO.translation() = Eigen::Vector3d(1.0, 0.0, 0.0);
  ASSERT_OK_AND_ASSIGN(VkcInfo info, client_->BuildVkc(spec));
  Eigen::Isometry3d goal = Eigen::Isometry3d::Identity();
  goal.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  goal.translation() = Eigen::Vector3d(1.5, 0.0, 0.0);
  v1::PlanOptions options = DoorRequest(0, 0).options();
  ASSERT_OK_AND_ASSIGN(auto answers, client_->Plan(info.vkc_id, info.dof_names,
                                                   {{.goal_object_pose = goal}}, options));
  ASSERT_EQ(answers.size(), 1u);
  ASSERT_EQ(answers[0].status, v1::SUCCESS)
      << answers[0].message << " / " << answers[0].validation.message();

  // In-process: the same VKC (the chair's own constraint) and options.
  ASSERT_OK_AND_ASSIGN(ObjectDescription object,
                       LoadObjectConfig(ProjectFile("configs/objects/chair.yaml")));
  ASSERT_EQ(object.constraint, ChainConstraint::kPlanar);
  ASSERT_OK_AND_ASSIGN(
      Vkc built, BuildObjectVkc(robot_, object, object.grasps[0],
                                {.X_W_root = spec.X_WO, .constraint = ChainConstraint::kPlanar}));
  auto vkc = std::make_shared<const Vkc>(std::move(built));
  ASSERT_EQ(vkc->model.dof_names, info.dof_names);
  ASSERT_OK_AND_ASSIGN(auto context, tasks::BuildPlanningContext(vkc, robot_, nullptr, ""));
  tasks::PlanItem item;
  item.goal_object_pose = goal;
  ASSERT_OK_AND_ASSIGN(auto local, tasks::PlanTasks(*context, {&item, 1}, DoorOptions()));
  ASSERT_EQ(local[0].status, tasks::PlanStatus::kSuccess) << local[0].message;
  const Eigen::MatrixXd& expected =
      local[0].timed->samples.cols() > 0 ? local[0].timed->samples : local[0].timed->waypoints;
  ASSERT_EQ(answers[0].X.cols(), expected.cols());
  EXPECT_LT((answers[0].X - expected).cwiseAbs().maxCoeff(), 1e-12);

  // The chair's root ends at the goal, on the floor plane all along.
  Data data(vkc->model);
  const int root = vkc->ObjectLinkIndex(object.tree.root_link);
  ASSERT_GE(root, 0);
  for (int k = 0; k < answers[0].X.cols(); ++k) {
    ForwardKinematics(vkc->model, data, answers[0].X.col(k));
    const Eigen::Isometry3d X_WF = ObjectLinkPose(*vkc, data, root);
    EXPECT_LT(std::abs(X_WF.translation().z()), 1e-3) << "sample " << k;
    EXPECT_LT(std::acos(std::min(1.0, X_WF.linear()(2, 2))), 0.01) << "sample " << k;
    if (k + 1 == answers[0].X.cols()) {
      EXPECT_LT((X_WF.translation() - goal.translation()).norm(), 1e-3);
      EXPECT_LT(Eigen::AngleAxisd(goal.linear().transpose() * X_WF.linear()).angle(), 0.01);
    }
  }
}

// Warm start over the wire (online replanning): an initial trajectory
// (n × T, T = num_waypoints) reaches the optimizer exactly as in-process;
// one with the wrong number of waypoints is an item-level INVALID_INPUT.
TEST_F(PlanRpcTest, WarmStartTrajectoryEqualsInProcessPlanTasks) {
  ASSERT_OK_AND_ASSIGN(auto context, tasks::BuildPlanningContext(vkc_, robot_, nullptr, ""));
  tasks::PlanItem item;
  ASSERT_OK_AND_ASSIGN(item.start_object, ObjectValuesToVkc(*vkc_, {{joint_, 0.0}}));
  ASSERT_OK_AND_ASSIGN(item.goal_object, ObjectValuesToVkc(*vkc_, {{joint_, 0.9}}));
  ASSERT_OK_AND_ASSIGN(auto first, tasks::PlanTasks(*context, {&item, 1}, DoorOptions()));
  ASSERT_EQ(first[0].status, tasks::PlanStatus::kSuccess) << first[0].message;
  // Replan to 1.0 rad from the previous plan's optimizer waypoints.
  item.initial_trajectory = first[0].waypoints;
  ASSERT_EQ(item.initial_trajectory.cols(), DoorOptions().num_waypoints);
  ASSERT_OK_AND_ASSIGN(item.goal_object, ObjectValuesToVkc(*vkc_, {{joint_, 1.0}}));
  ASSERT_OK_AND_ASSIGN(auto local, tasks::PlanTasks(*context, {&item, 1}, DoorOptions()));
  ASSERT_EQ(local[0].status, tasks::PlanStatus::kSuccess) << local[0].message;

  const v1::PlanOptions options = DoorRequest(0, 0).options();
  ASSERT_OK_AND_ASSIGN(auto answers, client_->Plan(vkc_wire_.vkc_id(), dofs_,
                                                   {{.start_object = {{joint_, 0.0}},
                                                     .goal_object = {{joint_, 1.0}},
                                                     .initial_trajectory = first[0].waypoints}},
                                                   options));
  ASSERT_EQ(answers[0].status, v1::SUCCESS) << answers[0].message;
  const Eigen::MatrixXd& expected =
      local[0].timed->samples.cols() > 0 ? local[0].timed->samples : local[0].timed->waypoints;
  ASSERT_EQ(answers[0].X.cols(), expected.cols());
  EXPECT_LT((answers[0].X - expected).cwiseAbs().maxCoeff(), 1e-12);
  // Not vacuous: without the warm start the same request plans differently.
  ASSERT_OK_AND_ASSIGN(
      auto cold,
      client_->Plan(vkc_wire_.vkc_id(), dofs_,
                    {{.start_object = {{joint_, 0.0}}, .goal_object = {{joint_, 1.0}}}}, options));
  ASSERT_EQ(cold[0].status, v1::SUCCESS);
  EXPECT_TRUE(cold[0].X.cols() != answers[0].X.cols() ||
              (cold[0].X - answers[0].X).cwiseAbs().maxCoeff() > 1e-9);

  const Eigen::MatrixXd short_warm = first[0].waypoints.leftCols(5);
  ASSERT_OK_AND_ASSIGN(auto bad, client_->Plan(vkc_wire_.vkc_id(), dofs_,
                                               {{.start_object = {{joint_, 0.0}},
                                                 .goal_object = {{joint_, 1.0}},
                                                 .initial_trajectory = short_warm}},
                                               options));
  EXPECT_EQ(bad[0].status, v1::INVALID_ITEM) << bad[0].message;
  EXPECT_THAT(bad[0].message, HasSubstr("initial_trajectory"));
}

}  // namespace
}  // namespace automoma
