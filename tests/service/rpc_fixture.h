#pragma once
// Fixtures of the socket tests: the real automoma-server (ServerProcess, on
// ephemeral ports) and a Client of it.
//
//  - SharedServerTest<Suite>: one server for the whole suite, started in
//    SetUpTestSuite with Suite::ServerArgs(); each test's SetUp asserts it
//    started and connects client_ with deadline Suite::kDeadlineS. A suite
//    that extends SetUp calls SharedServerTest::SetUp() first and returns
//    on HasFatalFailure().
//  - ServerPerTest: a fresh server per test, StartServer(args, deadline_s)
//    from the suite's SetUp.

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "client/client.h"
#include "engine/common/status_macros.h"
#include "tests/common/assets.h"
#include "tests/service/server_process.h"

namespace automoma::testing {

template <class Suite>
class SharedServerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { server_ = new ServerProcess(Suite::ServerArgs()); }
  static void TearDownTestSuite() {
    delete server_;
    server_ = nullptr;
  }
  void SetUp() override {
    ASSERT_TRUE(server_->started()) << server_->error();
    client_ = std::make_unique<Client>(
        ClientOptions{.address = server_->grpc_address(), .deadline_s = Suite::kDeadlineS});
  }

  static inline ServerProcess* server_ = nullptr;
  std::unique_ptr<Client> client_;
};

class ServerPerTest : public ::testing::Test {
 protected:
  /// Starts server_ with `args`, asserts it started and connects client_.
  void StartServer(std::vector<std::string> args, double deadline_s) {
    server_ = std::make_unique<ServerProcess>(std::move(args));
    ASSERT_TRUE(server_->started()) << server_->error();
    client_ = std::make_unique<Client>(
        ClientOptions{.address = server_->grpc_address(), .deadline_s = deadline_s});
  }

  std::unique_ptr<ServerProcess> server_;
  std::unique_ptr<Client> client_;
};

// Loads the default robot and the wall cabinet on a server and builds the
// door VKC with the front_center grasp (the cabinet at (1.1, 0, 0.9)); with
// a scene id, the base is narrowed to that scene.
inline absl::StatusOr<v1::BuildVkcResponse> LoadDoorVkc(Client& client, int& grasp,
                                                        const std::string& scene_id = "") {
  AUTOMOMA_ASSIGN_OR_RETURN(auto robot,
                            client.LoadRobot(ProjectFile("configs/robots/summit_franka.yaml")));
  v1::LoadObjectRequest load;
  load.mutable_config()->set_path(ProjectFile("configs/objects/wall_cabinet.yaml"));
  AUTOMOMA_ASSIGN_OR_RETURN(auto object,
                            client.Call(client.stub(), &v1::Planner::Stub::LoadObject, load));
  grasp = -1;
  for (int g = 0; g < object.grasps_size(); ++g) {
    if (object.grasps(g).name() == "front_center") grasp = g;
  }
  if (grasp < 0) return absl::NotFoundError("wall_cabinet has no grasp front_center");
  v1::BuildVkcRequest build;
  build.set_robot_id(robot.robot_id());
  build.set_object_id(object.object_id());
  build.set_grasp_index(grasp);
  build.mutable_x_wo()->mutable_position()->set_x(1.1);
  build.mutable_x_wo()->mutable_position()->set_z(0.9);
  build.set_scene_id(scene_id);
  return client.Call(client.stub(), &v1::Planner::Stub::BuildVkc, build);
}

}  // namespace automoma::testing
