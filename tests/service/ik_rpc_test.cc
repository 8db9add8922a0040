// SolveIk over a real socket against the real server binary: results equal
// the engine run in-process with the same seed; concurrent callers get the
// serial answers (dynamic batching does not change results); deadlines stop
// the work; bad input gets precise codes; a small cache budget evicts.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include "client/client.h"
#include "client/http_get.h"
#include "engine/ik/ik.h"
#include "engine/kinematics/robot.h"
#include "engine/objects/object_config.h"
#include "engine/scene/scene.h"
#include "engine/tasks/collision_ik.h"
#include "engine/tasks/planner.h"
#include "engine/validate/collision_world.h"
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
using ::automoma::testing::ProjectFile;
using ::automoma::testing::ServerProcess;
using ::automoma::testing::StatusIs;
using ::testing::HasSubstr;

const char kRobotYaml[] = "configs/robots/summit_franka.yaml";

// Value of the first sample `name{...}` whose line contains every part; -1 if absent.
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

// A target quaternion and position; the engine-side X is built exactly as the
// server builds it from the wire (normalised quaternion → rotation matrix).
struct Target {
  Eigen::Vector3d p;
  Eigen::Quaterniond q;
  Eigen::Isometry3d X() const {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = p;
    X.linear() = q.normalized().toRotationMatrix();
    return X;
  }
};

void TargetToWire(const Target& t, const std::string& link, v1::IkGoal* goal) {
  auto* pose = goal->mutable_link_pose();
  pose->set_frame(link);
  pose->set_parent_frame("world");
  pose->mutable_pose()->mutable_position()->set_x(t.p.x());
  pose->mutable_pose()->mutable_position()->set_y(t.p.y());
  pose->mutable_pose()->mutable_position()->set_z(t.p.z());
  pose->mutable_pose()->mutable_orientation()->set_w(t.q.w());
  pose->mutable_pose()->mutable_orientation()->set_x(t.q.x());
  pose->mutable_pose()->mutable_orientation()->set_y(t.q.y());
  pose->mutable_pose()->mutable_orientation()->set_z(t.q.z());
}

// Reachable targets: the end-effector pose at random configurations.
std::vector<Target> ReachableTargets(const RobotDescription& robot, int count, uint32_t seed) {
  const Model& model = robot.model;
  std::mt19937 rng(seed);
  Data data(model);
  std::vector<Target> targets;
  for (int c = 0; c < count; ++c) {
    Eigen::VectorXd q(model.num_dofs);
    for (int i = 0; i < model.num_dofs; ++i) {
      const double lo = std::isfinite(model.lower[i]) ? model.lower[i] : -3.0;
      const double hi = std::isfinite(model.upper[i]) ? model.upper[i] : 3.0;
      q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
    }
    ForwardKinematics(model, data, q);
    const Eigen::Isometry3d& X = data.X_WL[robot.end_effector];
    targets.push_back({X.translation(), Eigen::Quaterniond(X.linear())});
  }
  return targets;
}

// The parts of an IK answer that must be reproducible (not solve times).
void ExpectSameIkAnswer(const v1::IkResult& a, const v1::IkResult& b) {
  EXPECT_EQ(a.status(), b.status());
  ASSERT_EQ(a.solutions_size(), b.solutions_size());
  for (int k = 0; k < a.solutions_size(); ++k) {
    EXPECT_THAT(a.solutions(k).values(), ::testing::ElementsAreArray(b.solutions(k).values()));
    EXPECT_EQ(a.position_errors(k), b.position_errors(k));
    EXPECT_EQ(a.rotation_errors(k), b.rotation_errors(k));
  }
}

class IkRpcTest : public ::automoma::testing::SharedServerTest<IkRpcTest> {
 public:
  static std::vector<std::string> ServerArgs() {
    return {"--config", ProjectFile("configs/server.yaml"), "--max-batch", "64", "--threads", "2"};
  }
  static constexpr double kDeadlineS = 60;

 protected:
  void SetUp() override {
    SharedServerTest::SetUp();
    if (HasFatalFailure()) return;
    ASSERT_OK_AND_ASSIGN(RobotConfig config, ReadRobotConfigFile(ProjectFile(kRobotYaml)));
    ASSERT_OK_AND_ASSIGN(robot_, AssembleRobot(config));
    ASSERT_OK_AND_ASSIGN(loaded_, client_->LoadRobot(ProjectFile(kRobotYaml)));
  }

  absl::StatusOr<v1::SolveIkResponse> Ik(const v1::SolveIkRequest& request,
                                         Client* client = nullptr) {
    Client& c = client ? *client : *client_;
    return c.Call(c.stub(), &v1::Planner::Stub::SolveIk, request);
  }

  // A request of reachable pose goals on the robot.
  v1::SolveIkRequest PoseRequest(const std::vector<Target>& targets, uint64_t random_seed,
                                 uint32_t num_seeds) {
    v1::SolveIkRequest request;
    request.set_model_id(loaded_.robot_id());
    for (const Target& t : targets) TargetToWire(t, "panda_tcp", request.add_goals());
    request.mutable_options()->set_random_seed(random_seed);
    request.mutable_options()->set_num_seeds(num_seeds);
    return request;
  }

  // The engine options the server derives from a wire request with only
  // random_seed and num_seeds set.
  IkOptions EngineOptions(uint64_t random_seed, int num_seeds) const {
    IkOptions o;
    o.random_seed = random_seed;
    o.num_seeds = num_seeds;
    o.joint_weights = robot_.joint_weights;
    o.num_threads = 1;
    return o;
  }

  RobotDescription robot_;
  v1::LoadRobotResponse loaded_;
};

TEST_F(IkRpcTest, PoseIkOverTheSocketEqualsTheInProcessEngine) {
  const std::vector<Target> targets = ReachableTargets(robot_, 6, 11);
  ASSERT_OK_AND_ASSIGN(auto response, Ik(PoseRequest(targets, 5, 32)));
  ASSERT_EQ(response.results_size(), 6);

  std::vector<IkGoal> goals(targets.size());
  for (size_t g = 0; g < targets.size(); ++g) {
    goals[g].poses.push_back(
        {robot_.end_effector, Eigen::Isometry3d::Identity(), targets[g].X(), kFullPose});
  }
  ASSERT_OK_AND_ASSIGN(auto local, SolveIk(robot_.model, goals, EngineOptions(5, 32)));
  int solved = 0;
  Data data(robot_.model);
  for (size_t g = 0; g < targets.size(); ++g) {
    SCOPED_TRACE(g);
    const v1::IkResult& wire = response.results(g);
    EXPECT_EQ(wire.status(), local[g].outcome == IkOutcome::kSuccess ? v1::SUCCESS : v1::IK_FAIL);
    ASSERT_EQ(wire.solutions_size(), static_cast<int>(local[g].solutions.size()));
    for (int k = 0; k < wire.solutions_size(); ++k) {
      ASSERT_EQ(wire.solutions(k).names_size(), robot_.model.num_dofs);
      for (int i = 0; i < robot_.model.num_dofs; ++i) {
        EXPECT_EQ(wire.solutions(k).names(i), robot_.model.dof_names[i]);
        EXPECT_EQ(wire.solutions(k).values(i), local[g].solutions[k].q[i])
            << robot_.model.dof_names[i];
      }
      EXPECT_EQ(wire.position_errors(k), local[g].solutions[k].position_error);
      // Independent check: FK of the returned joints reaches the target.
      Eigen::VectorXd q(robot_.model.num_dofs);
      for (int i = 0; i < q.size(); ++i) q[i] = wire.solutions(k).values(i);
      ForwardKinematics(robot_.model, data, q);
      const Eigen::Isometry3d& X = data.X_WL[robot_.end_effector];
      EXPECT_LT((X.translation() - targets[g].p).norm(), 5e-3);
      EXPECT_LT(Eigen::Quaterniond(X.linear()).angularDistance(targets[g].q), 0.05);
    }
    solved += wire.status() == v1::SUCCESS;
  }
  EXPECT_GE(solved, 4);  // random reachable poses: nearly all solve with 32 seeds

  // The typed client API gives the same joints as Eigen vectors.
  std::vector<IkGoalSpec> specs;
  for (const Target& t : targets) specs.push_back({.link = "panda_tcp", .X_WL = t.X()});
  const std::vector<std::string> dofs(loaded_.dof_names().begin(), loaded_.dof_names().end());
  v1::IkOptions options;
  options.set_random_seed(5);
  options.set_num_seeds(32);
  ASSERT_OK_AND_ASSIGN(auto answers, client_->SolveIk(loaded_.robot_id(), dofs, specs, options));
  ASSERT_EQ(answers.size(), targets.size());
  for (size_t g = 0; g < targets.size(); ++g) {
    EXPECT_EQ(answers[g].status, response.results(g).status());
    ASSERT_EQ(answers[g].solutions.size(), local[g].solutions.size());
    // The typed API sends X_WL's quaternion, not the test's: equal up to rounding.
    for (size_t k = 0; k < answers[g].solutions.size(); ++k) {
      EXPECT_LT((answers[g].solutions[k] - local[g].solutions[k].q).norm(), 1e-6);
    }
  }
}

TEST_F(IkRpcTest, VkcObjectGoalOverTheSocketEqualsTheInProcessEngine) {
  v1::LoadObjectRequest load_object;
  load_object.mutable_config()->set_path(ProjectFile("configs/objects/wall_cabinet.yaml"));
  ASSERT_OK_AND_ASSIGN(auto object,
                       client_->Call(client_->stub(), &v1::Planner::Stub::LoadObject, load_object));
  v1::BuildVkcRequest build;
  build.set_robot_id(loaded_.robot_id());
  build.set_object_id(object.object_id());
  build.set_grasp_index(0);
  build.mutable_x_wo()->mutable_position()->set_x(1.2);
  build.mutable_x_wo()->mutable_position()->set_z(1.3);
  ASSERT_OK_AND_ASSIGN(auto vkc_wire,
                       client_->Call(client_->stub(), &v1::Planner::Stub::BuildVkc, build));

  // The same VKC in-process (as ServerCore::BuildVkc builds it).
  ASSERT_OK_AND_ASSIGN(ObjectDescription local_object,
                       LoadObjectConfig(ProjectFile("configs/objects/wall_cabinet.yaml")));
  Eigen::Isometry3d X_W_root = Eigen::Isometry3d::Identity();
  X_W_root.translation() = Eigen::Vector3d(1.2, 0, 1.3);
  ASSERT_OK_AND_ASSIGN(
      Vkc vkc, BuildObjectVkc(robot_, local_object, local_object.grasps[0],
                              {.X_W_root = X_W_root, .constraint = ChainConstraint::kFixed}));
  ASSERT_EQ(vkc.num_object_dofs, 1);
  const std::string joint = local_object.task_joints.at(0);

  v1::SolveIkRequest request;
  request.set_model_id(vkc_wire.vkc_id());
  request.mutable_options()->set_random_seed(9);
  request.mutable_options()->set_num_seeds(24);
  std::vector<IkGoal> goals;
  for (double angle : {0.3, 0.8}) {
    auto* goal = request.add_goals()->mutable_object_state();
    goal->add_names(joint);
    goal->add_values(angle);
    ASSERT_OK_AND_ASSIGN(IkGoal g, MakeVkcGoal(vkc, std::map<std::string, double>{{joint, angle}}));
    goals.push_back(g);
  }
  ASSERT_OK_AND_ASSIGN(auto response, Ik(request));
  IkOptions options;
  options.random_seed = 9;
  options.num_seeds = 24;
  options.num_threads = 1;
  ASSERT_OK_AND_ASSIGN(options.joint_weights,
                       RobotVectorToVkc(vkc, robot_.model, robot_.joint_weights, 1.0));
  ASSERT_OK_AND_ASSIGN(auto local, SolveVkcIk(vkc, goals, options));
  ASSERT_EQ(response.results_size(), 2);
  for (int g = 0; g < 2; ++g) {
    SCOPED_TRACE(g);
    EXPECT_EQ(response.results(g).status(),
              local[g].outcome == IkOutcome::kSuccess ? v1::SUCCESS : v1::IK_FAIL);
    ASSERT_EQ(response.results(g).solutions_size(), static_cast<int>(local[g].solutions.size()));
    for (int k = 0; k < response.results(g).solutions_size(); ++k) {
      for (int i = 0; i < vkc.num_dofs(); ++i) {
        EXPECT_EQ(response.results(g).solutions(k).values(i), local[g].solutions[k].q[i]);
      }
      // Independent: the chain closes at the answer (residual from the VKC model).
      Eigen::VectorXd x(vkc.num_dofs());
      for (int i = 0; i < x.size(); ++i) x[i] = response.results(g).solutions(k).values(i);
      ChainWorkspace ws(vkc);
      Eigen::VectorXd residual(vkc.num_residuals());
      ChainResidual(vkc, ws, x, residual);
      EXPECT_LT(residual.norm(), 0.06);  // within the 5 mm / 0.05 rad tolerances
    }
  }
  EXPECT_EQ(response.results(0).status(), v1::SUCCESS);

  // check_collision without a scene on a VKC: self collision only, with the
  // planner's context (ServerCore::GetIkCollisionModel); equals in-process.
  request.mutable_options()->set_check_collision(true);
  ASSERT_OK_AND_ASSIGN(auto checked, Ik(request));
  auto shared_vkc = std::make_shared<const Vkc>(vkc);
  ASSERT_OK_AND_ASSIGN(auto context,
                       tasks::BuildPlanningContext(shared_vkc, robot_, nullptr, "", {}));
  const tasks::IkCollisionModel cm = tasks::IkCollisionModelFromPlanning(*context);
  ASSERT_NE(cm.self_checker, nullptr);
  EXPECT_EQ(cm.world_checker, nullptr);
  ASSERT_OK_AND_ASSIGN(
      auto local_checked,
      tasks::SolveCollisionFreeIk(shared_vkc->model, shared_vkc.get(), cm, goals, options));
  // Independent self check: the validator's context built here.
  ASSERT_OK_AND_ASSIGN(validate::ValidationContext vctx,
                       validate::MakeValidationContext(*shared_vkc, &robot_, nullptr));
  ASSERT_NE(vctx.self_checker, nullptr);
  Data vdata(shared_vkc->model);
  ASSERT_EQ(checked.results_size(), 2);
  for (int g = 0; g < 2; ++g) {
    SCOPED_TRACE(g);
    EXPECT_EQ(checked.results(g).status(),
              local_checked[g].outcome == IkOutcome::kSuccess ? v1::SUCCESS : v1::IK_FAIL);
    ASSERT_EQ(checked.results(g).solutions_size(),
              static_cast<int>(local_checked[g].solutions.size()));
    for (int k = 0; k < checked.results(g).solutions_size(); ++k) {
      Eigen::VectorXd x(vkc.num_dofs());
      for (int i = 0; i < x.size(); ++i) x[i] = checked.results(g).solutions(k).values(i);
      EXPECT_EQ(x, local_checked[g].solutions[k].q);
      EXPECT_FALSE(vctx.self_checker->CheckSelf(x, vdata).in_collision);
    }
  }
  EXPECT_EQ(checked.results(0).status(), v1::SUCCESS) << checked.results(0).message();
}

TEST_F(IkRpcTest, SixteenConcurrentClientsGetTheSerialAnswers) {
  // Mixed FK and IK calls; the serial answers first, one call at a time.
  const std::vector<Target> targets = ReachableTargets(robot_, 32, 23);
  std::vector<v1::SolveIkRequest> ik_requests;
  for (int r = 0; r < 8; ++r) {
    ik_requests.push_back(
        PoseRequest({targets.begin() + 4 * r, targets.begin() + 4 * r + 4}, 3, 16));
  }
  v1::ForwardKinematicsRequest fk;
  fk.set_model_id(loaded_.robot_id());
  fk.add_links("panda_tcp");
  for (int c = 0; c < 4; ++c) {
    auto* joints = fk.add_configurations();
    for (int i = 0; i < loaded_.dof_names_size(); ++i) {
      joints->add_names(loaded_.dof_names(i));
      joints->add_values(0.1 * c + 0.05 * i - 0.2);
    }
  }
  std::vector<v1::SolveIkResponse> serial;
  for (const auto& request : ik_requests) {
    ASSERT_OK_AND_ASSIGN(auto response, Ik(request));
    serial.push_back(response);
  }
  ASSERT_OK_AND_ASSIGN(auto fk_serial,
                       client_->Call(client_->stub(), &v1::Planner::Stub::ForwardKinematics, fk));

  constexpr int kThreads = 16, kCallsPerThread = 6;
  std::atomic<int> answered{0}, mismatched{0}, failed{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      Client client(ClientOptions{.address = server_->grpc_address(), .deadline_s = 120});
      for (int c = 0; c < kCallsPerThread; ++c) {
        if ((t + c) % 3 == 2) {
          auto response = client.Call(client.stub(), &v1::Planner::Stub::ForwardKinematics, fk);
          if (!response.ok()) {
            ++failed;
            continue;
          }
          ++answered;
          if (response->SerializeAsString() != fk_serial.SerializeAsString()) ++mismatched;
          continue;
        }
        const int r = (t * kCallsPerThread + c) % static_cast<int>(ik_requests.size());
        auto response = client.Call(client.stub(), &v1::Planner::Stub::SolveIk, ik_requests[r]);
        if (!response.ok()) {
          ++failed;
          continue;
        }
        ++answered;
        bool same = response->results_size() == serial[r].results_size();
        for (int g = 0; same && g < response->results_size(); ++g) {
          v1::IkResult a = response->results(g), b = serial[r].results(g);
          a.clear_solve_time_s();
          b.clear_solve_time_s();
          same = a.SerializeAsString() == b.SerializeAsString();
        }
        if (!same) {
          ++mismatched;
          for (int g = 0; g < response->results_size(); ++g)
            ExpectSameIkAnswer(response->results(g), serial[r].results(g));
        }
      }
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(failed.load(), 0);
  EXPECT_EQ(answered.load(), kThreads * kCallsPerThread);  // none lost
  EXPECT_EQ(mismatched.load(), 0);

  ASSERT_OK_AND_ASSIGN(std::string body, HttpGet(server_->metrics_address(), "/metrics"));
  // Batching happened: more goals than engine calls were needed.
  const double batches = MetricValue(body, "automoma_batch_size_count", {"rpc=\"SolveIk\""});
  const double goals = MetricValue(body, "automoma_batch_size_sum", {"rpc=\"SolveIk\""});
  EXPECT_GT(batches, 0);
  EXPECT_GT(goals, batches);
  EXPECT_GE(
      MetricValue(body, "automoma_item_outcomes_total", {"rpc=\"SolveIk\"", "status=\"SUCCESS\""}),
      1);
  ASSERT_OK_AND_ASSIGN(HealthState health, client_->CheckHealth());
  EXPECT_EQ(health, HealthState::kServing);
}

TEST_F(IkRpcTest, DeadlineStopsAHugeBatchAndTheServerStaysResponsive) {
  // 64 unreachable goals × 200,000 seeds: minutes of work if nothing stopped it.
  v1::SolveIkRequest request;
  request.set_model_id(loaded_.robot_id());
  for (int g = 0; g < 64; ++g)
    TargetToWire({Eigen::Vector3d(50.0 + g, 0, 1), Eigen::Quaterniond::Identity()}, "panda_tcp",
                 request.add_goals());
  request.mutable_options()->set_num_seeds(200000);
  Client hurried(
      ClientOptions{.address = server_->grpc_address(), .deadline_s = 0.05, .max_attempts = 1});
  const auto start = std::chrono::steady_clock::now();
  EXPECT_THAT(Ik(request, &hurried), StatusIs(absl::StatusCode::kDeadlineExceeded, ::testing::_));
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);

  // The server stops the work: the workers go idle and the queue drains
  // (generous bound; the full work would take minutes).
  double busy = -1, queued = -1;
  for (int i = 0; i < 100; ++i) {
    ASSERT_OK_AND_ASSIGN(std::string body, HttpGet(server_->metrics_address(), "/metrics"));
    busy = MetricValue(body, "automoma_busy_workers", {"rpc=\"SolveIk\""});
    queued = MetricValue(body, "automoma_queue_depth", {"rpc=\"SolveIk\""});
    if (busy == 0 && queued == 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  EXPECT_EQ(busy, 0);
  EXPECT_EQ(queued, 0);
  // A following call is served (10 s deadline, a few ms of work).
  Client next(
      ClientOptions{.address = server_->grpc_address(), .deadline_s = 10, .max_attempts = 1});
  ASSERT_OK_AND_ASSIGN(auto response, Ik(PoseRequest(ReachableTargets(robot_, 1, 3), 1, 8), &next));
  EXPECT_EQ(response.results_size(), 1);

  // A client cancel mid-solve is honoured the same way.
  grpc::ClientContext context;
  v1::SolveIkResponse cancelled_response;
  std::thread canceller([&context] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    context.TryCancel();
  });
  const grpc::Status status = client_->stub().SolveIk(&context, request, &cancelled_response);
  canceller.join();
  EXPECT_EQ(status.error_code(), grpc::StatusCode::CANCELLED);
  ASSERT_OK_AND_ASSIGN(auto after, Ik(PoseRequest(ReachableTargets(robot_, 1, 4), 1, 8), &next));
  EXPECT_EQ(after.results_size(), 1);
}

TEST_F(IkRpcTest, TimeBudgetGivesPerGoalTimedOut) {
  v1::SolveIkRequest request;
  request.set_model_id(loaded_.robot_id());
  TargetToWire({Eigen::Vector3d(40, 0, 1), Eigen::Quaterniond::Identity()}, "panda_tcp",
               request.add_goals());
  request.mutable_options()->set_num_seeds(1 << 20);
  request.mutable_options()->set_time_budget_s(0.05);
  ASSERT_OK_AND_ASSIGN(auto response, Ik(request));
  ASSERT_EQ(response.results_size(), 1);
  EXPECT_EQ(response.results(0).status(), v1::TIMED_OUT);
  EXPECT_THAT(response.results(0).message(), HasSubstr("time budget"));
  // An unreachable goal with few seeds is IK_FAIL, counted by status.
  request.mutable_options()->set_num_seeds(8);
  request.mutable_options()->set_time_budget_s(0);
  ASSERT_OK_AND_ASSIGN(auto failed, Ik(request));
  EXPECT_EQ(failed.results(0).status(), v1::IK_FAIL);
  ASSERT_OK_AND_ASSIGN(std::string body, HttpGet(server_->metrics_address(), "/metrics"));
  EXPECT_GE(
      MetricValue(body, "automoma_item_outcomes_total", {"rpc=\"SolveIk\"", "status=\"IK_FAIL\""}),
      1);
  EXPECT_GE(MetricValue(body, "automoma_item_outcomes_total",
                        {"rpc=\"SolveIk\"", "status=\"TIMED_OUT\""}),
            1);
}

struct BadIk {
  std::string name;
  std::function<void(v1::SolveIkRequest&)> edit;  // applied to a valid one-goal request
  absl::StatusCode code;
  std::string message;
};

TEST_F(IkRpcTest, BadIkInputGetsPreciseErrorsAndServerStaysHealthy) {
  // A VKC for the object-goal cases, and one that is evicted.
  v1::LoadObjectRequest load_object;
  load_object.mutable_config()->set_path(ProjectFile("configs/objects/dishwasher.yaml"));
  ASSERT_OK_AND_ASSIGN(auto object,
                       client_->Call(client_->stub(), &v1::Planner::Stub::LoadObject, load_object));
  v1::BuildVkcRequest build;
  build.set_robot_id(loaded_.robot_id());
  build.set_object_id(object.object_id());
  build.mutable_x_wo()->mutable_position()->set_x(1.0);
  ASSERT_OK_AND_ASSIGN(auto vkc,
                       client_->Call(client_->stub(), &v1::Planner::Stub::BuildVkc, build));
  build.mutable_x_wo()->mutable_position()->set_x(1.1);
  ASSERT_OK_AND_ASSIGN(auto doomed,
                       client_->Call(client_->stub(), &v1::Planner::Stub::BuildVkc, build));
  v1::EvictRequest evict;
  evict.add_ids(doomed.vkc_id());
  ASSERT_OK(client_->Call(client_->stub(), &v1::Planner::Stub::Evict, evict).status());
  const std::string object_joint = "door_joint";  // the dishwasher's task joint

  const Target target = ReachableTargets(robot_, 1, 5)[0];
  auto pose = [](v1::SolveIkRequest& r) {
    return r.mutable_goals(0)->mutable_link_pose()->mutable_pose();
  };
  auto add_seed = [this](v1::SolveIkRequest& r) {
    auto* seed = r.mutable_goals(0)->add_seeds();
    for (int i = 0; i < loaded_.dof_names_size(); ++i) {
      seed->add_names(loaded_.dof_names(i));
      seed->add_values(0.0);
    }
    return seed;
  };
  auto object_goal = [&](double value) {
    return [&, value](v1::SolveIkRequest& r) {
      r.set_model_id(vkc.vkc_id());
      auto* state = r.mutable_goals(0)->mutable_object_state();
      state->add_names(object_joint);
      state->add_values(value);
    };
  };
  using Code = absl::StatusCode;
  const std::vector<BadIk> cases = {
      {"empty request", [](auto& r) { r.clear_goals(); }, Code::kInvalidArgument,
       "at least one goal"},
      {"unknown id", [](auto& r) { r.set_model_id("robot-nothing"); }, Code::kNotFound,
       "unknown robot id"},
      {"not a model id", [](auto& r) { r.set_model_id("scene-1"); }, Code::kNotFound,
       "expected a robot- or vkc- id"},
      {"evicted id", [&](auto& r) { r.set_model_id(doomed.vkc_id()); }, Code::kNotFound,
       "was evicted"},
      {"nan position", [&](auto& r) { pose(r)->mutable_position()->set_y(std::nan("")); },
       Code::kInvalidArgument, "goals[0].link_pose.pose.position has a non-finite component"},
      {"inf quaternion", [&](auto& r) { pose(r)->mutable_orientation()->set_x(INFINITY); },
       Code::kInvalidArgument, "orientation has a non-finite component"},
      {"non-unit quaternion", [&](auto& r) { pose(r)->mutable_orientation()->set_w(2.0); },
       Code::kInvalidArgument, "expected a unit quaternion"},
      {"unknown link",
       [](auto& r) { r.mutable_goals(0)->mutable_link_pose()->set_frame("no_link"); },
       Code::kInvalidArgument, "'no_link' is not a link of the model"},
      {"other parent frame",
       [](auto& r) { r.mutable_goals(0)->mutable_link_pose()->set_parent_frame("base_link"); },
       Code::kInvalidArgument, "parent_frame: 'base_link' is not supported"},
      {"no target", [](auto& r) { r.mutable_goals(0)->clear_link_pose(); }, Code::kInvalidArgument,
       "goals[0] has no target"},
      {"no pose", [](auto& r) { r.mutable_goals(0)->mutable_link_pose()->clear_pose(); },
       Code::kInvalidArgument, "pose is missing"},
      {"short mask",
       [](auto& r) {
         for (int k = 0; k < 5; ++k) r.mutable_goals(0)->add_axis_mask(1);
       },
       Code::kInvalidArgument, "axis_mask has 5 values"},
      {"fractional mask",
       [](auto& r) {
         for (double m : {1.0, 1.0, 1.0, 0.5, 1.0, 1.0}) r.mutable_goals(0)->add_axis_mask(m);
       },
       Code::kInvalidArgument, "axis_mask[3] is 0.5"},
      {"one rotation axis",
       [](auto& r) {
         for (double m : {1, 1, 1, 0, 0, 1}) r.mutable_goals(0)->add_axis_mask(m);
       },
       Code::kInvalidArgument, "constrains one rotation axis"},
      {"seed missing joint",
       [&](auto& r) {
         auto* s = add_seed(r);
         s->mutable_names()->RemoveLast();
         s->mutable_values()->RemoveLast();
       },
       Code::kInvalidArgument, "goals[0].seeds[0] names 9 joints but the model has 10 DoF"},
      {"seed nan", [&](auto& r) { add_seed(r)->set_values(1, std::nan("")); },
       Code::kInvalidArgument, "is not finite"},
      {"seed extra joint",
       [&](auto& r) {
         auto* s = add_seed(r);
         s->add_names("knee");
         s->add_values(0);
       },
       Code::kInvalidArgument, "'knee' is not a DoF"},
      {"object goal on a robot",
       [&](auto& r) {
         auto* s = r.mutable_goals(0)->mutable_object_state();
         s->add_names("door");
         s->add_values(0.1);
       },
       Code::kInvalidArgument, "needs a VKC model"},
      {"object goal outside limits", object_goal(99.0), Code::kInvalidArgument,
       "outside its limits"},
      {"object goal unknown joint",
       [&](auto& r) {
         object_goal(0.1)(r);
         r.mutable_goals(0)->mutable_object_state()->set_names(0, "lid");
       },
       Code::kInvalidArgument, "goals[0].object_state"},
      {"negative tolerance", [](auto& r) { r.mutable_options()->set_position_tolerance(-1e-3); },
       Code::kInvalidArgument, "options.position_tolerance must be positive and finite"},
      {"nan tolerance", [](auto& r) { r.mutable_options()->set_rotation_tolerance(std::nan("")); },
       Code::kInvalidArgument, "options.rotation_tolerance"},
      {"negative budget", [](auto& r) { r.mutable_options()->set_time_budget_s(-1); },
       Code::kInvalidArgument, "options.time_budget_s"},
      {"too many seeds", [](auto& r) { r.mutable_options()->set_num_seeds(4000000000u); },
       Code::kInvalidArgument, "options.num_seeds 4000000000 exceeds"},
      {"oversize batch",
       [](auto& r) {
         for (int g = 0; g < 64; ++g) *r.add_goals() = r.goals(0);
       },
       Code::kResourceExhausted, "65 goals exceed the server's max_batch_size of 64"},
      {"unknown collision scene",
       [](auto& r) {
         r.mutable_options()->set_check_collision(true);
         r.mutable_options()->set_scene_id("scene-0000");
       },
       Code::kNotFound, "scene-0000"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    v1::SolveIkRequest request = PoseRequest({target}, 1, 8);
    c.edit(request);
    EXPECT_THAT(Ik(request), StatusIs(c.code, HasSubstr(c.message)));
  }
  ASSERT_OK_AND_ASSIGN(HealthState health, client_->CheckHealth());
  EXPECT_EQ(health, HealthState::kServing);
  ASSERT_OK_AND_ASSIGN(auto fine, Ik(PoseRequest({target}, 1, 8)));
  EXPECT_EQ(fine.results_size(), 1);
}

// A small cluttered room for collision-aware IK: a table with boxes, a
// shelf board above it and a pillar, in front of the robot (inline YAML, so
// the test needs no scene file).
const char kClutterScene[] = R"(name: ik_clutter
bounds: {min: [-1.0, -1.5, -0.05], max: [2.0, 1.5, 1.8]}
elements:
  - {name: floor, type: box, size: [3.0, 3.0, 0.05], xyz: [0.5, 0, -0.025], tags: [floor]}
  - {name: table, type: box, size: [0.6, 1.2, 0.05], xyz: [1.2, 0, 0.7]}
  - {name: table_base, type: box, size: [0.3, 0.3, 0.675], xyz: [1.2, 0, 0.3375]}
  - {name: box_a, type: box, size: [0.12, 0.12, 0.25], xyz: [1.05, 0.2, 0.85]}
  - {name: box_b, type: box, size: [0.15, 0.1, 0.15], xyz: [1.1, -0.25, 0.8]}
  - {name: can, type: cylinder, radius: 0.05, length: 0.2, xyz: [1.3, 0.05, 0.825]}
  - {name: shelf, type: box, size: [0.5, 1.0, 0.02], xyz: [1.25, 0, 1.2]}
  - {name: pillar, type: cylinder, radius: 0.06, length: 1.8, xyz: [0.6, 0.55, 0.9]}
)";

// The same world built here (not from the scene loader): the reference
// checker's input.
collision::CollisionWorld ClutterWorld() {
  auto at = [](double x, double y, double z) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = Eigen::Vector3d(x, y, z);
    return X;
  };
  collision::CollisionWorld w;
  w.AddBox("table", {0.6, 1.2, 0.05}, at(1.2, 0, 0.7));
  w.AddBox("table_base", {0.3, 0.3, 0.675}, at(1.2, 0, 0.3375));
  w.AddBox("box_a", {0.12, 0.12, 0.25}, at(1.05, 0.2, 0.85));
  w.AddBox("box_b", {0.15, 0.1, 0.15}, at(1.1, -0.25, 0.8));
  w.AddCylinder("can", 0.05, 0.2, at(1.3, 0.05, 0.825));
  w.AddBox("shelf", {0.5, 1.0, 0.02}, at(1.25, 0, 1.2));
  w.AddCylinder("pillar", 0.06, 1.8, at(0.6, 0.55, 0.9));
  return w;
}

TEST_F(IkRpcTest, CollisionAwareIkIsFreeByFclAndEqualsTheInProcessEngine) {
  v1::LoadSceneRequest load_scene;
  load_scene.mutable_scene()->set_inline_text(kClutterScene);
  ASSERT_OK_AND_ASSIGN(auto scene_loaded,
                       client_->Call(client_->stub(), &v1::Planner::Stub::LoadScene, load_scene));

  // Reference: world-only FCL checker on the hand-built world.
  ASSERT_OK_AND_ASSIGN(
      collision::ExactChecker reference,
      collision::ExactChecker::Create(robot_.tree, robot_.model, ClutterWorld(), nullptr));
  Data data(robot_.model);
  // Targets: TCP poses over the table, among the boxes, of random
  // configurations (base within 1 m of the origin) that are collision free.
  std::mt19937 rng(21);
  std::vector<Target> targets;
  for (int tries = 0; tries < 200000 && targets.size() < 6; ++tries) {
    Eigen::VectorXd q(robot_.model.num_dofs);
    for (int i = 0; i < q.size(); ++i) {
      const double lo = std::isfinite(robot_.model.lower[i]) ? robot_.model.lower[i] : -1.0;
      const double hi = std::isfinite(robot_.model.upper[i]) ? robot_.model.upper[i] : 1.0;
      q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
    }
    ForwardKinematics(robot_.model, data, q);
    const Eigen::Isometry3d X = data.X_WL[robot_.end_effector];
    const Eigen::Vector3d p = X.translation();
    if (p.x() < 0.95 || p.x() > 1.45 || std::abs(p.y()) > 0.4 || p.z() < 0.76 || p.z() > 1.1)
      continue;
    if (reference.CheckWorld(q, data).in_collision) continue;
    targets.push_back({p, Eigen::Quaterniond(X.linear())});
  }
  ASSERT_EQ(targets.size(), 6u);

  v1::SolveIkRequest request = PoseRequest(targets, 9, 128);
  request.mutable_options()->set_max_solutions(4);
  request.mutable_options()->set_check_collision(true);
  request.mutable_options()->set_scene_id(scene_loaded.scene_id());
  ASSERT_OK_AND_ASSIGN(auto response, Ik(request));
  ASSERT_EQ(response.results_size(), 6);

  // In-process: the model the server documents (ServerCore::
  // GetIkCollisionModel): fitted spheres, the scene without its floor.
  ASSERT_OK_AND_ASSIGN(SceneDescription scene,
                       ParseScene(kClutterScene, ProjectFile("configs/scenes"), "inline"));
  ASSERT_OK_AND_ASSIGN(validate::SceneCollisionWorld world,
                       validate::BuildCollisionWorld(scene, {"floor"}));
  ASSERT_OK_AND_ASSIGN(sdf::Esdf esdf, BuildSceneEsdf(scene, scene.bounds, 0.02, {"floor"}));
  ASSERT_OK_AND_ASSIGN(
      const tasks::IkCollisionModel local_model,
      tasks::BuildIkCollisionModel(robot_.tree, robot_.model, nullptr, &world.world,
                                   std::make_shared<const sdf::Esdf>(std::move(esdf))));
  std::vector<IkGoal> goals(targets.size());
  for (size_t g = 0; g < targets.size(); ++g) {
    goals[g].poses.push_back(
        {robot_.end_effector, Eigen::Isometry3d::Identity(), targets[g].X(), kFullPose});
  }
  IkOptions options = EngineOptions(9, 128);
  options.enough_solutions = 4;
  ASSERT_OK_AND_ASSIGN(
      auto local, tasks::SolveCollisionFreeIk(robot_.model, nullptr, local_model, goals, options));
  int solved = 0;
  for (size_t g = 0; g < targets.size(); ++g) {
    SCOPED_TRACE(g);
    const v1::IkResult& wire = response.results(g);
    EXPECT_EQ(wire.status(), local[g].outcome == IkOutcome::kSuccess ? v1::SUCCESS : v1::IK_FAIL)
        << wire.message();
    ASSERT_EQ(wire.solutions_size(), static_cast<int>(local[g].solutions.size()));
    for (int k = 0; k < wire.solutions_size(); ++k) {
      Eigen::VectorXd q(robot_.model.num_dofs);
      for (int i = 0; i < q.size(); ++i) q[i] = wire.solutions(k).values(i);
      EXPECT_EQ(q, local[g].solutions[k].q);
      EXPECT_FALSE(reference.CheckWorld(q, data).in_collision) << q.transpose();
      ForwardKinematics(robot_.model, data, q);
      EXPECT_LT((data.X_WL[robot_.end_effector].translation() - targets[g].p).norm(), 5e-3);
    }
    solved += wire.status() == v1::SUCCESS;
  }
  // Every target has a free solution (the sampled one).
  EXPECT_GE(solved, 5);

  // Without the check, the same targets give colliding solutions.
  v1::SolveIkRequest plain = PoseRequest(targets, 9, 32);
  plain.mutable_options()->set_max_solutions(1000);  // every unique solution
  ASSERT_OK_AND_ASSIGN(auto unchecked, Ik(plain));
  int colliding = 0, total = 0;
  for (const v1::IkResult& r : unchecked.results()) {
    for (const v1::JointVector& s : r.solutions()) {
      Eigen::VectorXd q(robot_.model.num_dofs);
      for (int i = 0; i < q.size(); ++i) q[i] = s.values(i);
      ++total;
      colliding += reference.CheckWorld(q, data).in_collision;
    }
  }
  EXPECT_GT(colliding, 0) << "of " << total;
  std::printf("collision-aware: %d/6 solved; unchecked: %d of %d solutions collide\n", solved,
              colliding, total);

  // A second call reuses the cached collision model: same answer.
  ASSERT_OK_AND_ASSIGN(auto again, Ik(request));
  for (int g = 0; g < again.results_size(); ++g)
    ExpectSameIkAnswer(again.results(g), response.results(g));
}

// SolveIk on a VKC in the scene that holds its object: the object's own
// element (the wall cabinet the hand grasps) must be left out of the world,
// or every answer "collides" with the handle in the hand. Independent check
// of the answers: an FCL world of the scene without that element.
TEST_F(IkRpcTest, CollisionAwareVkcIkLeavesTheObjectsOwnElementOut) {
  v1::LoadSceneRequest load_scene;
  load_scene.mutable_scene()->set_path(ProjectFile("configs/scenes/kitchen_basic.yaml"));
  ASSERT_OK_AND_ASSIGN(auto scene_loaded,
                       client_->Call(client_->stub(), &v1::Planner::Stub::LoadScene, load_scene));
  v1::LoadObjectRequest load_object;
  load_object.mutable_config()->set_path(ProjectFile("configs/objects/wall_cabinet.yaml"));
  ASSERT_OK_AND_ASSIGN(auto object,
                       client_->Call(client_->stub(), &v1::Planner::Stub::LoadObject, load_object));
  ASSERT_OK_AND_ASSIGN(SceneDescription scene,
                       LoadScene(ProjectFile("configs/scenes/kitchen_basic.yaml")));
  const SceneElement* element = scene.FindElement("wall_cabinet");
  ASSERT_NE(element, nullptr);
  v1::BuildVkcRequest build;
  build.set_robot_id(loaded_.robot_id());
  build.set_object_id(object.object_id());
  build.set_grasp_index(0);
  {
    const Eigen::Vector3d p = element->X_WE.translation();
    const Eigen::Quaterniond q(element->X_WE.linear());
    auto* pose = build.mutable_x_wo();
    pose->mutable_position()->set_x(p.x());
    pose->mutable_position()->set_y(p.y());
    pose->mutable_position()->set_z(p.z());
    pose->mutable_orientation()->set_w(q.w());
    pose->mutable_orientation()->set_x(q.x());
    pose->mutable_orientation()->set_y(q.y());
    pose->mutable_orientation()->set_z(q.z());
  }
  ASSERT_OK_AND_ASSIGN(auto vkc_wire,
                       client_->Call(client_->stub(), &v1::Planner::Stub::BuildVkc, build));
  v1::SolveIkRequest request;
  request.set_model_id(vkc_wire.vkc_id());
  request.mutable_options()->set_random_seed(3);
  request.mutable_options()->set_num_seeds(256);
  request.mutable_options()->set_check_collision(true);
  request.mutable_options()->set_scene_id(scene_loaded.scene_id());
  auto* goal = request.add_goals()->mutable_object_state();
  goal->add_names("door_joint");
  goal->add_values(0.0);
  // Without the element: the handle is part of the world.
  ASSERT_OK_AND_ASSIGN(auto blocked, Ik(request));
  ASSERT_EQ(blocked.results_size(), 1);
  EXPECT_NE(blocked.results(0).status(), v1::SUCCESS)
      << "every answer should touch the cabinet it grasps";
  request.mutable_options()->set_object_element("wall_cabinet");
  ASSERT_OK_AND_ASSIGN(auto response, Ik(request));
  ASSERT_EQ(response.results(0).status(), v1::SUCCESS) << response.results(0).message();
  // Reference world: the scene without the cabinet and the floor (the
  // wheels rest on it), the robot's links only.
  ASSERT_OK_AND_ASSIGN(validate::SceneCollisionWorld world,
                       validate::BuildCollisionWorld(scene, {"wall_cabinet", "floor"}));
  ASSERT_OK_AND_ASSIGN(
      collision::ExactChecker reference,
      collision::ExactChecker::Create(robot_.tree, robot_.model, world.world, nullptr));
  Data data(robot_.model);
  for (const auto& solution : response.results(0).solutions()) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(robot_.model.num_dofs);
    for (int i = 0; i < solution.names_size(); ++i) {
      const int d = robot_.model.DofIndex(solution.names(i));
      if (d >= 0) q[d] = solution.values(i);
    }
    EXPECT_FALSE(reference.CheckWorld(q, data).in_collision);
  }
  // A robot holds no object; an element needs a scene; it must exist.
  v1::SolveIkRequest robot_request = PoseRequest(ReachableTargets(robot_, 1, 3), 1, 8);
  *robot_request.mutable_options() = request.options();
  EXPECT_THAT(Ik(robot_request),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("object_element")));
  v1::SolveIkRequest no_scene = request;
  no_scene.mutable_options()->clear_scene_id();
  EXPECT_THAT(Ik(no_scene), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("scene_id")));
  v1::SolveIkRequest unknown = request;
  unknown.mutable_options()->set_object_element("no_such_element");
  EXPECT_THAT(Ik(unknown),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("no_such_element")));
}

TEST_F(IkRpcTest, CollisionAwareIkBadInputs) {
  const std::vector<Target> targets = ReachableTargets(robot_, 1, 3);
  v1::SolveIkRequest request = PoseRequest(targets, 1, 8);
  request.mutable_options()->set_check_collision(true);
  request.mutable_options()->set_scene_id("scene-doesnotexist");
  EXPECT_THAT(Ik(request), StatusIs(absl::StatusCode::kNotFound, HasSubstr("scene-doesnotexist")));
  // scene_id without check_collision is a mistake, not silently ignored.
  request.mutable_options()->set_check_collision(false);
  EXPECT_THAT(Ik(request),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("check_collision")));
  // check_collision without a scene: self-collision only, answered.
  request.mutable_options()->set_check_collision(true);
  request.mutable_options()->clear_scene_id();
  ASSERT_OK_AND_ASSIGN(auto response, Ik(request));
  ASSERT_EQ(response.results_size(), 1);
  EXPECT_NE(response.results(0).status(), v1::INVALID_ITEM) << response.results(0).message();
  // The server is still healthy.
  request.mutable_options()->set_check_collision(false);
  EXPECT_THAT(Ik(request), ::automoma::testing::IsOk());
}

TEST(IkRpcLimitsTest, MessageSizeQueueLimitAndSmallCacheBudget) {
  // Robot bytes as the server estimates them, from a normal server.
  ServerProcess probe({"--config", ProjectFile("configs/server.yaml")});
  ASSERT_TRUE(probe.started()) << probe.error();
  Client probe_client(ClientOptions{.address = probe.grpc_address(), .deadline_s = 30});
  ASSERT_OK_AND_ASSIGN(auto robot, probe_client.LoadRobot(ProjectFile(kRobotYaml)));
  v1::ListCacheRequest list;
  list.set_kind("robot");
  ASSERT_OK_AND_ASSIGN(auto listed,
                       probe_client.Call(probe_client.stub(), &v1::Planner::Stub::ListCache, list));
  ASSERT_EQ(listed.entries_size(), 1);
  const double robot_bytes = listed.entries(0).bytes();

  // Budget for one robot and a half: a second robot evicts the first.
  const double budget_mb = 1.5 * robot_bytes / (1 << 20);
  ServerProcess server({"--config", ProjectFile("configs/server.yaml"), "--cache-budget-mb",
                        std::to_string(budget_mb), "--max-message-mb", "1", "--max-queued", "16"});
  ASSERT_TRUE(server.started()) << server.error();
  Client client(
      ClientOptions{.address = server.grpc_address(), .deadline_s = 30, .max_attempts = 1});
  std::ifstream in(ProjectFile(kRobotYaml));
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::string rel = "urdf: summit_franka.urdf";
  yaml.replace(yaml.find(rel), rel.size(),
               "urdf: " + ProjectFile("configs/robots/summit_franka.urdf"));
  std::vector<std::string> ids;
  for (int variant = 0; variant < 3; ++variant) {
    v1::LoadRobotRequest load;
    load.mutable_config()->set_inline_text(yaml + "\n# variant " + std::to_string(variant) + "\n");
    ASSERT_OK_AND_ASSIGN(auto loaded,
                         client.Call(client.stub(), &v1::Planner::Stub::LoadRobot, load));
    ids.push_back(loaded.robot_id());
  }
  EXPECT_NE(ids[0], ids[1]);
  ASSERT_OK_AND_ASSIGN(auto cached,
                       client.Call(client.stub(), &v1::Planner::Stub::ListCache, list));
  EXPECT_EQ(cached.entries_size(), 1);
  EXPECT_LE(cached.summaries(0).bytes(), cached.budget_bytes());
  v1::SolveIkRequest request;
  TargetToWire({Eigen::Vector3d(0.5, 0, 1), Eigen::Quaterniond::Identity()}, "",
               request.add_goals());
  request.mutable_options()->set_num_seeds(8);
  request.set_model_id(ids[0]);
  EXPECT_THAT(client.Call(client.stub(), &v1::Planner::Stub::SolveIk, request),
              StatusIs(absl::StatusCode::kNotFound,
                       HasSubstr("was evicted from the cache; load it again")));
  request.set_model_id(ids[2]);
  ASSERT_OK_AND_ASSIGN(auto solved,
                       client.Call(client.stub(), &v1::Planner::Stub::SolveIk, request));
  EXPECT_EQ(solved.results_size(), 1);  // empty frame = the end effector
  ASSERT_OK_AND_ASSIGN(std::string body, HttpGet(server.metrics_address(), "/metrics"));
  EXPECT_GE(MetricValue(body, "automoma_cache_evictions_total", {"kind=\"robot\""}), 2);

  // More goals than the queue holds: shed at once, UNAVAILABLE (retryable).
  v1::SolveIkRequest many = request;
  for (int g = 0; g < 20; ++g) *many.add_goals() = request.goals(0);
  EXPECT_THAT(client.Call(client.stub(), &v1::Planner::Stub::SolveIk, many),
              StatusIs(absl::StatusCode::kUnavailable,
                       HasSubstr("server overloaded: 0 items queued, 21 more do not fit "
                                 "(max_queued_items = 16)")));
  // A message over the server's 1 MiB limit.
  v1::SolveIkRequest huge = request;
  huge.mutable_goals(0)->mutable_link_pose()->set_frame(std::string(2 << 20, 'x'));
  EXPECT_THAT(client.Call(client.stub(), &v1::Planner::Stub::SolveIk, huge),
              StatusIs(absl::StatusCode::kResourceExhausted, HasSubstr("larger than max")));
  ASSERT_OK_AND_ASSIGN(HealthState health, client.CheckHealth());
  EXPECT_EQ(health, HealthState::kServing);
  ASSERT_OK(client.Call(client.stub(), &v1::Planner::Stub::SolveIk, request).status());
}

}  // namespace
}  // namespace automoma
