// End-to-end: the real server binary on ephemeral ports, called through the
// client library over real sockets, scraped over HTTP, stopped with SIGTERM.

#include <signal.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "client/client.h"
#include "client/http_get.h"
#include "engine/common/version.h"
#include "tests/common/status_matchers.h"
#include "tests/service/rpc_fixture.h"
#include "tests/service/server_process.h"

namespace automoma {
namespace {

using ::automoma::testing::ServerProcess;
using ::automoma::testing::StatusIs;
using ::testing::HasSubstr;

// Value of the first sample `name{labels...}` whose label text contains
// every string in `label_parts`; -1 if absent.
double MetricValue(const std::string& body, const std::string& name,
                   std::vector<std::string> label_parts) {
  std::istringstream lines(body);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind(name + "{", 0) != 0 && line.rfind(name + " ", 0) != 0) continue;
    bool all = true;
    for (const auto& part : label_parts) all = all && line.find(part) != std::string::npos;
    if (all) return std::stod(line.substr(line.rfind(' ') + 1));
  }
  return -1;
}

class ServerIntegrationTest : public ::automoma::testing::ServerPerTest {
 protected:
  void SetUp() override {
    StartServer(
        {"--config", std::string(AUTOMOMA_SOURCE_DIR) + "/configs/server.yaml", "--threads", "3"},
        10);
  }
};

TEST_F(ServerIntegrationTest, HealthAndInfo) {
  ASSERT_OK_AND_ASSIGN(HealthState health, client_->CheckHealth());
  EXPECT_EQ(health, HealthState::kServing);
  ASSERT_OK_AND_ASSIGN(HealthState planner_health, client_->CheckHealth("automoma.v1.Planner"));
  EXPECT_EQ(planner_health, HealthState::kServing);
  ASSERT_OK_AND_ASSIGN(HealthState unknown, client_->CheckHealth("no.such.Service"));
  EXPECT_EQ(unknown, HealthState::kServiceUnknown);

  ASSERT_OK_AND_ASSIGN(v1::ServerInfo info, client_->GetServerInfo());
  EXPECT_EQ(info.version(), std::string(kVersion));
  EXPECT_EQ(info.backend(), "cpu");
  EXPECT_EQ(info.worker_threads(), 3u);  // from --threads, overriding the config
  EXPECT_GE(info.uptime_s(), 0.0);
  EXPECT_LT(info.uptime_s(), 600.0);
  EXPECT_FALSE(info.build_flags().empty());
  EXPECT_THAT(
      std::vector<std::string>(info.implemented_rpcs().begin(), info.implemented_rpcs().end()),
      ::testing::Contains("GetServerInfo"));
}

TEST_F(ServerIntegrationTest, UnimplementedRpcsSayUnimplemented) {
  // Every RPC not listed as implemented must answer UNIMPLEMENTED (not hang, not crash).
  ASSERT_OK_AND_ASSIGN(v1::ServerInfo info, client_->GetServerInfo());
  const std::set<std::string> implemented(info.implemented_rpcs().begin(),
                                          info.implemented_rpcs().end());
  auto& stub = client_->stub();
  auto check = [&](const std::string& name, auto method, auto request) {
    if (implemented.contains(name)) return;
    auto result = client_->Call(stub, method, request);
    EXPECT_THAT(result, StatusIs(absl::StatusCode::kUnimplemented, ::testing::_)) << name;
  };
  check("LoadRobot", &v1::Planner::Stub::LoadRobot, v1::LoadRobotRequest());
  check("LoadObject", &v1::Planner::Stub::LoadObject, v1::LoadObjectRequest());
  check("LoadScene", &v1::Planner::Stub::LoadScene, v1::LoadSceneRequest());
  check("BuildVkc", &v1::Planner::Stub::BuildVkc, v1::BuildVkcRequest());
  check("ForwardKinematics", &v1::Planner::Stub::ForwardKinematics, v1::ForwardKinematicsRequest());
  check("SolveIk", &v1::Planner::Stub::SolveIk, v1::SolveIkRequest());
  check("Plan", &v1::Planner::Stub::Plan, v1::PlanRequest());
  check("PlanMotion", &v1::Planner::Stub::PlanMotion, v1::PlanMotionRequest());
  check("Validate", &v1::Planner::Stub::Validate, v1::ValidateRequest());
  check("ListCache", &v1::Planner::Stub::ListCache, v1::ListCacheRequest());
  check("Evict", &v1::Planner::Stub::Evict, v1::EvictRequest());
  // The server is still healthy afterwards.
  ASSERT_OK_AND_ASSIGN(HealthState health, client_->CheckHealth());
  EXPECT_EQ(health, HealthState::kServing);
}

TEST_F(ServerIntegrationTest, MetricsCountRpcsByMethodAndCode) {
  ASSERT_OK_AND_ASSIGN(std::string before, HttpGet(server_->metrics_address(), "/metrics"));
  const double info_before =
      std::max(0.0, MetricValue(before, "automoma_rpc_requests_total",
                                {"method=\"GetServerInfo\"", "code=\"OK\""}));
  for (int i = 0; i < 3; ++i) ASSERT_OK(client_->GetServerInfo().status());
  (void)client_->Call(client_->stub(), &v1::Planner::Stub::Plan, v1::PlanRequest());

  ASSERT_OK_AND_ASSIGN(std::string after, HttpGet(server_->metrics_address(), "/metrics"));
  EXPECT_EQ(MetricValue(after, "automoma_rpc_requests_total",
                        {"method=\"GetServerInfo\"", "code=\"OK\""}),
            info_before + 3);
  EXPECT_EQ(MetricValue(after, "automoma_rpc_latency_seconds_count", {"method=\"GetServerInfo\""}),
            info_before + 3);
  EXPECT_GE(MetricValue(after, "automoma_rpc_requests_total", {"method=\"Plan\""}), 1);
  EXPECT_GT(MetricValue(after, "automoma_process_uptime_seconds", {}), 0);
  EXPECT_THAT(after, HasSubstr("# TYPE automoma_rpc_latency_seconds histogram"));
  EXPECT_THAT(HttpGet(server_->metrics_address(), "/nothing-here"),
              StatusIs(absl::StatusCode::kInternal, HasSubstr("404")));
}

TEST_F(ServerIntegrationTest, SigtermDrainsAndExitsZero) {
  ASSERT_OK(client_->GetServerInfo().status());
  EXPECT_EQ(server_->StopWith(SIGTERM), 0) << server_->Stderr();
  const std::string log = server_->Stderr();
  EXPECT_THAT(log, HasSubstr("msg=draining"));
  EXPECT_THAT(log, HasSubstr("msg=stopped"));
  // Now the port is closed: the client gets UNAVAILABLE after its retries.
  Client late(
      ClientOptions{.address = server_->grpc_address(), .deadline_s = 1, .max_attempts = 2});
  EXPECT_THAT(late.GetServerInfo(), StatusIs(absl::StatusCode::kUnavailable, ::testing::_));
}

TEST(ServerStartup, SigintAlsoExitsZero) {
  ServerProcess server;
  ASSERT_TRUE(server.started()) << server.error();
  EXPECT_EQ(server.StopWith(SIGINT), 0) << server.Stderr();
}

TEST(ServerStartup, LogLinesAreStructured) {
  ServerProcess server({"--log-level", "debug"});
  ASSERT_TRUE(server.started()) << server.error();
  ASSERT_EQ(server.StopWith(SIGTERM), 0);
  const std::regex line_format(
      R"(^ts=\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z level=(debug|info|warning|error) msg=.*$)");
  std::istringstream lines(server.Stderr());
  int count = 0;
  for (std::string line; std::getline(lines, line); ++count) {
    EXPECT_TRUE(std::regex_match(line, line_format)) << line;
  }
  EXPECT_GE(count, 3);  // listening, signal, draining, stopped
}

struct BadStartCase {
  std::string name;
  std::string config_text;        // written to a file and passed with --config ("" = none)
  std::vector<std::string> args;  // extra flags
  std::string expected_message;
};

void PrintTo(const BadStartCase& c, std::ostream* os) { *os << c.name; }

class BadStartTest : public ::testing::TestWithParam<BadStartCase> {};

TEST_P(BadStartTest, ExitsNonZeroWithClearMessage) {
  const BadStartCase& c = GetParam();
  std::vector<std::string> args = c.args;
  const std::string path =
      (std::filesystem::temp_directory_path() / ("automoma_bad_" + c.name + ".yaml")).string();
  if (!c.config_text.empty()) {
    std::ofstream(path) << c.config_text;
    args.insert(args.begin(), {"--config", path});
  }
  const auto result = automoma::testing::RunServerToExit(args);
  EXPECT_NE(result.exit_code, 0);
  EXPECT_GT(result.exit_code, 0) << "timed out or crashed";
  EXPECT_THAT(result.stderr_text, HasSubstr(c.expected_message));
  std::filesystem::remove(path);
}

INSTANTIATE_TEST_SUITE_P(
    Config, BadStartTest,
    ::testing::Values(
        BadStartCase{"unknown_key",
                     "listen_address: 127.0.0.1:0\nlisten_adress: x\n",
                     {},
                     "unknown key 'listen_adress'"},
        BadStartCase{"bad_address", "listen_address: localhost\n", {}, "is not host:port"},
        BadStartCase{"bad_port", "listen_address: 127.0.0.1:99999\n", {}, "has no valid port"},
        BadStartCase{
            "wrong_type", "worker_threads: many\n", {}, "worker_threads: expected an integer"},
        BadStartCase{"bad_yaml", "listen_address: [unclosed\n", {}, "config error"},
        BadStartCase{
            "bad_level", "log_level: loud\n", {}, "not one of debug, info, warning, error"},
        BadStartCase{
            "missing_root", "asset_roots: [/definitely/not/here]\n", {}, "is not a folder"},
        BadStartCase{
            "unreadable", "", {"--config", "/definitely/not/here.yaml"}, "cannot read config file"},
        BadStartCase{"flag_bad_address",
                     "",
                     {"--metrics", "nohost"},
                     "metrics_address 'nohost' is not host:port"},
        BadStartCase{"negative_budget",
                     "cache_budget_mb: -5\n",
                     {},
                     "cache_budget_mb: -5 is out of range [0.01, 1048576]"}),
    [](const auto& info) { return info.param.name; });

TEST(ServerStartup, PortInUseIsAnError) {
  ServerProcess first;
  ASSERT_TRUE(first.started()) << first.error();
  const auto result = automoma::testing::RunServerToExit(
      {"--listen", first.grpc_address(), "--metrics", "127.0.0.1:0"});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_THAT(result.stderr_text, HasSubstr("cannot listen on"));
}

}  // namespace
}  // namespace automoma
