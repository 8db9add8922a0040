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

}  // namespace automoma::testing
