// Load shedding and drain over a real socket (issue #14, defect 13), with
// the server in-process (PlanningServer) so the test can drain it while a
// call runs: a full batching queue and the in-flight call limit answer
// UNAVAILABLE with gRPC's "grpc-retry-pushback-ms" trailer, and while
// draining the health service still answers — NOT_SERVING — and new work
// calls get UNAVAILABLE "server is draining" while the call in flight
// finishes.
#include <grpcpp/grpcpp.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <future>
#include <thread>

#include "absl/strings/str_cat.h"
#include "client/client.h"
#include "server/server.h"
#include "tests/common/assets.h"
#include "tests/common/status_matchers.h"

namespace automoma {
namespace {

using ::automoma::testing::ProjectFile;
using ::testing::HasSubstr;
using namespace std::chrono_literals;

server::ServerConfig Config() {
  server::ServerConfig config;
  config.listen_address = "127.0.0.1:0";
  config.metrics_address = "";
  config.asset_roots = {ProjectFile("configs")};
  config.worker_threads = 1;
  return config;
}

struct RawAnswer {
  grpc::Status status;
  std::string pushback;  // the grpc-retry-pushback-ms trailer, or ""
};

// One call on the raw stub (no client retries), with its trailers.
template <typename Request, typename Response>
RawAnswer RawCall(v1::Planner::Stub& stub,
                  grpc::Status (v1::Planner::Stub::*method)(grpc::ClientContext*, const Request&,
                                                            Response*),
                  const Request& request, double deadline_s = 30) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() +
                       std::chrono::milliseconds(static_cast<int64_t>(deadline_s * 1000)));
  Response response;
  RawAnswer answer;
  answer.status = (stub.*method)(&context, request, &response);
  const auto& trailers = context.GetServerTrailingMetadata();
  if (auto it = trailers.find("grpc-retry-pushback-ms"); it != trailers.end())
    answer.pushback = std::string(it->second.data(), it->second.size());
  return answer;
}

// An IK goal out of reach: the solver runs until its time budget.
v1::SolveIkRequest UnreachableIk(const std::string& robot_id, int goals, double budget_s) {
  v1::SolveIkRequest request;
  request.set_model_id(robot_id);
  for (int g = 0; g < goals; ++g) {
    auto* pose = request.add_goals()->mutable_link_pose();
    pose->set_frame("panda_tcp");
    pose->set_parent_frame("world");
    pose->mutable_pose()->mutable_position()->set_x(50.0 + g);
    pose->mutable_pose()->mutable_orientation()->set_w(1);
  }
  request.mutable_options()->set_num_seeds(200000);
  request.mutable_options()->set_time_budget_s(budget_s);
  return request;
}

class OverloadRpcTest : public ::testing::Test {
 protected:
  void Start(server::ServerConfig config) {
    auto started = server::PlanningServer::Start(config);
    ASSERT_OK(started.status());
    server_ = *std::move(started);
    address_ = absl::StrCat("127.0.0.1:", server_->grpc_port());
    client_ = std::make_unique<Client>(
        ClientOptions{.address = address_, .deadline_s = 30, .max_attempts = 1});
    ASSERT_OK_AND_ASSIGN(const auto robot,
                         client_->LoadRobot(ProjectFile("configs/robots/summit_franka.yaml")));
    robot_id_ = robot.robot_id();
  }

  std::unique_ptr<server::PlanningServer> server_;
  std::string address_;
  std::unique_ptr<Client> client_;
  std::string robot_id_;
};

TEST_F(OverloadRpcTest, AFullQueueIsUnavailableWithARetryPushback) {
  server::ServerConfig config = Config();
  config.max_queued_items = 4;
  ASSERT_NO_FATAL_FAILURE(Start(config));
  v1::Planner::Stub& stub = client_->stub();
  // The one worker solves A (1 s); B's 4 goals fill the queue behind it.
  auto a = std::async(std::launch::async, [&] {
    return RawCall(stub, &v1::Planner::Stub::SolveIk, UnreachableIk(robot_id_, 1, 1.0));
  });
  std::this_thread::sleep_for(200ms);
  auto b = std::async(std::launch::async, [&] {
    return RawCall(stub, &v1::Planner::Stub::SolveIk, UnreachableIk(robot_id_, 4, 0.05));
  });
  std::this_thread::sleep_for(200ms);
  const RawAnswer c = RawCall(stub, &v1::Planner::Stub::SolveIk, UnreachableIk(robot_id_, 1, 0.05));
  EXPECT_EQ(c.status.error_code(), grpc::StatusCode::UNAVAILABLE) << c.status.error_message();
  EXPECT_THAT(c.status.error_message(),
              HasSubstr("server overloaded: 4 items queued, 1 more do not fit "
                        "(max_queued_items = 4); retry after ~"));
  ASSERT_FALSE(c.pushback.empty()) << "no grpc-retry-pushback-ms trailer";
  EXPECT_GT(std::stoll(c.pushback), 0);
  EXPECT_TRUE(a.get().status.ok());
  EXPECT_TRUE(b.get().status.ok());
  // Once drained the same call is served.
  EXPECT_TRUE(
      RawCall(stub, &v1::Planner::Stub::SolveIk, UnreachableIk(robot_id_, 1, 0.05)).status.ok());
}

TEST_F(OverloadRpcTest, CallsBeyondTheInflightLimitAreUnavailableWithARetryPushback) {
  server::ServerConfig config = Config();
  config.worker_threads = 2;
  config.max_inflight_calls = 1;
  ASSERT_NO_FATAL_FAILURE(Start(config));
  v1::Planner::Stub& stub = client_->stub();
  // A long unbatched call: a 4 × 4 × 2 m scene's ESDF at 1.5 cm (~9.5 M voxels).
  v1::LoadSceneRequest scene;
  scene.mutable_scene()->set_inline_text(
      "name: hall\nbounds: {min: [-2, -2, 0], max: [2, 2, 2]}\n"
      "elements:\n  - {name: crate, type: box, size: [0.5, 0.5, 0.5], xyz: [0, 0, 0.25]}\n");
  scene.set_esdf_resolution(0.015);
  auto load = std::async(std::launch::async,
                         [&] { return RawCall(stub, &v1::Planner::Stub::LoadScene, scene); });
  v1::ForwardKinematicsRequest fk;
  fk.set_model_id(robot_id_);
  RawAnswer refused;
  while (load.wait_for(1ms) != std::future_status::ready) {
    RawAnswer answer = RawCall(stub, &v1::Planner::Stub::ForwardKinematics, fk);
    if (answer.status.error_code() == grpc::StatusCode::UNAVAILABLE) {
      refused = answer;
      break;
    }
  }
  EXPECT_EQ(refused.status.error_code(), grpc::StatusCode::UNAVAILABLE)
      << "no call was refused while LoadScene ran";
  EXPECT_THAT(refused.status.error_message(),
              HasSubstr("server overloaded: 1 calls in flight (max_inflight_calls = 1); "
                        "ForwardKinematics refused, retry after ~"));
  EXPECT_FALSE(refused.pushback.empty());
  EXPECT_TRUE(load.get().status.ok());
  EXPECT_TRUE(RawCall(stub, &v1::Planner::Stub::ForwardKinematics, fk).status.ok());
}

TEST_F(OverloadRpcTest, WhileDrainingHealthIsNotServingAndNewCallsAreUnavailable) {
  ASSERT_NO_FATAL_FAILURE(Start(Config()));
  v1::Planner::Stub& stub = client_->stub();
  // In flight when the drain starts: 1.5 s of IK.
  auto running = std::async(std::launch::async, [&] {
    return RawCall(stub, &v1::Planner::Stub::SolveIk, UnreachableIk(robot_id_, 1, 1.5));
  });
  std::this_thread::sleep_for(200ms);
  ASSERT_OK_AND_ASSIGN(const HealthState before, client_->CheckHealth());
  EXPECT_EQ(before, HealthState::kServing);
  auto drain = std::async(std::launch::async, [&] { server_->Drain(10.0); });
  // The health service still answers, and says NOT_SERVING.
  absl::StatusOr<HealthState> health = HealthState::kServing;
  for (int i = 0; i < 100 && health.ok() && *health == HealthState::kServing; ++i) {
    std::this_thread::sleep_for(5ms);
    health = client_->CheckHealth();
  }
  ASSERT_OK(health.status());
  EXPECT_EQ(*health, HealthState::kNotServing);
  ASSERT_OK_AND_ASSIGN(const HealthState planner, client_->CheckHealth("automoma.v1.Planner"));
  EXPECT_EQ(planner, HealthState::kNotServing);
  // New work is turned away, retryably, with a hint.
  const RawAnswer late =
      RawCall(stub, &v1::Planner::Stub::SolveIk, UnreachableIk(robot_id_, 1, 0.05));
  EXPECT_EQ(late.status.error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_THAT(late.status.error_message(), HasSubstr("server is draining"));
  EXPECT_FALSE(late.pushback.empty());
  // The call in flight finishes normally.
  const RawAnswer finished = running.get();
  EXPECT_TRUE(finished.status.ok()) << finished.status.error_message();
  drain.get();
}

}  // namespace
}  // namespace automoma
