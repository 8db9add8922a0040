// ServerCore in-process with hostile inline text (issue #14, defects 2 and 6):
// an alias bomb as inline robot, object, scene or job YAML, deeply nested
// YAML and a deeply nested inline URDF are INVALID_ARGUMENT naming the limit,
// at once and without crashing a request thread with a small stack.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <functional>

#include "server/server_core.h"
#include "tests/common/assets.h"
#include "tests/common/parser_bombs.h"
#include "tests/common/small_stack.h"
#include "tests/common/status_matchers.h"

namespace automoma::server {
namespace {

using ::automoma::testing::ProjectFile;
using ::automoma::testing::RunOnSmallStack;
using ::automoma::testing::StatusIs;
using ::testing::HasSubstr;

constexpr absl::StatusCode kInvalid = absl::StatusCode::kInvalidArgument;

ServerConfig TestConfig() {
  ServerConfig config;
  config.asset_roots = {ProjectFile("configs")};
  config.worker_threads = 1;
  return config;
}

AssetRequest Inline(std::string text) {
  AssetRequest request;
  request.inline_text = std::move(text);
  return request;
}

// Every inline entry point a client can send YAML or URDF text to.
std::vector<std::pair<std::string, std::function<absl::Status(ServerCore&, const std::string&)>>>
Loaders() {
  return {
      {"robot", [](ServerCore& core,
                   const std::string& text) { return core.LoadRobot(Inline(text)).status(); }},
      {"object", [](ServerCore& core,
                    const std::string& text) { return core.LoadObject(Inline(text)).status(); }},
      {"scene",
       [](ServerCore& core, const std::string& text) {
         return core.LoadScene(Inline(text), 0.05).status();
       }},
      {"job",
       [](ServerCore& core, const std::string& text) {
         return core.PrepareDatasetJob(Inline(text), "", 0).status();
       }},
  };
}

TEST(ParseLimitsTest, AliasBombAsInlineYamlFailsAtOnceNamingTheLimit) {
  ServerCore core(TestConfig());
  const std::string bomb = ::automoma::testing::YamlAliasBomb(9, 9);
  for (const auto& [kind, load] : Loaders()) {
    SCOPED_TRACE(kind);
    const auto start = std::chrono::steady_clock::now();
    EXPECT_THAT(load(core, bomb), StatusIs(kInvalid, HasSubstr("exceeds the limit of 1000000 "
                                                               "(kMaxYamlExpandedNodes)")));
    // The request had a 2 s deadline and ran 45 s; this catches a hang.
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));
  }
}

TEST(ParseLimitsTest, DeepInlineYamlAndUrdfFailWithoutCrashingASmallStack) {
  ServerCore core(TestConfig());
  const std::string yaml =
      ::automoma::testing::DeepYaml(::automoma::testing::YamlNesting::kFlowMap, 100'000);
  std::string urdf = "<robot name=\"deep\"><link name=\"base\">";
  for (int i = 0; i < 100'000; ++i) urdf += "<a>";
  for (int i = 0; i < 100'000; ++i) urdf += "</a>";
  urdf += "</link></robot>";
  RunOnSmallStack([&] {
    for (const auto& [kind, load] : Loaders()) {
      SCOPED_TRACE(kind);
      EXPECT_THAT(load(core, yaml), StatusIs(kInvalid, HasSubstr("(kMaxYamlDepth)")));
    }
    EXPECT_THAT(core.LoadRobot(Inline(urdf)).status(),
                StatusIs(kInvalid, HasSubstr("XML nesting depth exceeds 256 at line 1")));
    EXPECT_THAT(core.LoadObject(Inline(urdf)).status(),
                StatusIs(kInvalid, HasSubstr("XML nesting depth exceeds 256 at line 1")));
  });
}

TEST(ParseLimitsTest, MessagesNameTheInlineSourceNotAServerPath) {
  ServerCore core(TestConfig());
  const absl::Status status = core.LoadRobot(Inline(::automoma::testing::YamlAliasBomb())).status();
  EXPECT_THAT(status, StatusIs(kInvalid, HasSubstr("<inline robot config>:7: YAML node count")));
  EXPECT_THAT(std::string(status.message()), ::testing::Not(HasSubstr(ProjectFile(""))));
}

}  // namespace
}  // namespace automoma::server
