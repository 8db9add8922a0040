// Security and config checks without sockets: the bearer-token policy
// (auth_policy.h), the numeric ranges of every config key (defect 12 of
// issue #14), TLS/auth keys and the loopback rule of ValidateServerConfig,
// and the method label of the RPC metrics (defect 10).

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>

#include "engine/common/sha256.h"
#include "server/auth_policy.h"
#include "server/config.h"
#include "server/metrics_interceptor.h"
#include "tests/common/status_matchers.h"
#include "tests/common/temp_dir.h"

namespace automoma::server {
namespace {

using ::automoma::testing::StatusIs;
using ::automoma::testing::TempDir;
using ::testing::HasSubstr;
using ::testing::Not;

constexpr char kUser[] = "user-token-0123456789abcdef";
constexpr char kAdmin[] = "admin-token-0123456789abcdef";

std::string Write(const TempDir& dir, const std::string& name, const std::string& text,
                  int mode = 0600) {
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  ::chmod(path.c_str(), mode);
  return path;
}

// ---------------------------------------------------------------- token files

TEST(TokenFile, IgnoresCommentsAndBlankLinesAndTrims) {
  TempDir dir;
  const std::string path =
      Write(dir, "tokens", absl::StrCat("# ci tokens\n\n  ", kUser, "  \n\t", kAdmin, "\n"));
  ASSERT_OK_AND_ASSIGN(TokenFile file, LoadTokenFile(path, "auth.tokens_file"));
  EXPECT_EQ(file.digests.size(), 2u);
  EXPECT_FALSE(file.world_readable);
}

TEST(TokenFile, RefusesAFileWithoutTokens) {
  TempDir dir;
  const std::string path = Write(dir, "tokens", "# nothing yet\n\n");
  EXPECT_THAT(LoadTokenFile(path, "auth.tokens_file"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("has no tokens")));
}

TEST(TokenFile, RefusesShortTokensWithoutEchoingThem) {
  TempDir dir;
  const std::string path = Write(dir, "tokens", absl::StrCat(kUser, "\nhunter2\n"));
  const auto result = LoadTokenFile(path, "auth.tokens_file");
  EXPECT_THAT(result, StatusIs(absl::StatusCode::kInvalidArgument,
                               HasSubstr("line 2: token of 7 characters; at least 16")));
  EXPECT_THAT(result.status().message(), Not(HasSubstr("hunter2")));
}

TEST(TokenFile, RefusesInnerWhitespace) {
  TempDir dir;
  const std::string path = Write(dir, "tokens", "two words-0123456789abcdef\n");
  EXPECT_THAT(LoadTokenFile(path, "auth.tokens_file"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("line 1")));
}

TEST(TokenFile, ReportsWorldReadableAndMissingFiles) {
  TempDir dir;
  const std::string path = Write(dir, "tokens", absl::StrCat(kUser, "\n"), 0644);
  ASSERT_OK_AND_ASSIGN(TokenFile file, LoadTokenFile(path, "auth.tokens_file"));
  EXPECT_TRUE(file.world_readable);
  std::vector<std::string> warnings;
  ASSERT_OK(AuthPolicy::Load(AuthConfig{.tokens_file = path, .admin_tokens_file = ""}, &warnings)
                .status());
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_THAT(warnings[0], HasSubstr("readable by every local user"));
  EXPECT_THAT(LoadTokenFile((dir / "absent").string(), "auth.tokens_file"),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("auth.tokens_file")));
}

// ---------------------------------------------------------------- the policy

class AuthPolicyTest : public ::testing::Test {
 protected:
  AuthPolicy policy_{{Sha256Hex(kUser)}, {Sha256Hex(kAdmin)}};
  absl::Status Check(std::string_view method, std::vector<std::string> headers) const {
    std::vector<std::string_view> views(headers.begin(), headers.end());
    return policy_.Check(method, views);
  }
};

TEST_F(AuthPolicyTest, HealthAndReflectionNeedNoToken) {
  EXPECT_OK(Check("/grpc.health.v1.Health/Check", {}));
  EXPECT_OK(Check("/grpc.health.v1.Health/Watch", {}));
  EXPECT_OK(Check("/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo", {}));
}

TEST_F(AuthPolicyTest, EverythingElseNeedsAKnownBearerToken) {
  EXPECT_THAT(Check("/automoma.v1.Planner/GetServerInfo", {}),
              StatusIs(absl::StatusCode::kUnauthenticated, HasSubstr("Bearer <token>")));
  EXPECT_THAT(Check("/automoma.v1.Planner/GetServerInfo", {"Bearer wrong-token-0123456789"}),
              StatusIs(absl::StatusCode::kUnauthenticated, HasSubstr("unknown bearer token")));
  EXPECT_THAT(Check("/automoma.v1.Planner/GetServerInfo", {absl::StrCat("Basic ", kUser)}),
              StatusIs(absl::StatusCode::kUnauthenticated, HasSubstr("not 'Bearer <token>'")));
  EXPECT_THAT(Check("/automoma.v1.Planner/GetServerInfo", {kUser}),
              StatusIs(absl::StatusCode::kUnauthenticated, ::testing::_));
  EXPECT_THAT(Check("/automoma.v1.Planner/GetServerInfo",
                    {absl::StrCat("Bearer ", kUser), absl::StrCat("Bearer ", kAdmin)}),
              StatusIs(absl::StatusCode::kUnauthenticated, HasSubstr("more than one")));
  // A prefix or extension of a token is not the token.
  EXPECT_THAT(Check("/automoma.v1.Planner/Plan", {absl::StrCat("Bearer ", kUser, "x")}),
              StatusIs(absl::StatusCode::kUnauthenticated, ::testing::_));
  EXPECT_OK(Check("/automoma.v1.Planner/GetServerInfo", {absl::StrCat("Bearer ", kUser)}));
  EXPECT_OK(Check("/automoma.v1.Planner/Plan", {absl::StrCat("bearer ", kAdmin)}));
  // Unknown methods need a token too (then gRPC answers UNIMPLEMENTED).
  EXPECT_THAT(Check("/no.Such/Method", {}),
              StatusIs(absl::StatusCode::kUnauthenticated, ::testing::_));
}

TEST_F(AuthPolicyTest, MutatingRpcsNeedAnAdminToken) {
  for (const char* method : {"LoadRobot", "LoadObject", "LoadScene", "Evict", "GenerateDataset"}) {
    const std::string path = absl::StrCat("/automoma.v1.Planner/", method);
    EXPECT_THAT(Check(path, {absl::StrCat("Bearer ", kUser)}),
                StatusIs(absl::StatusCode::kPermissionDenied,
                         HasSubstr(absl::StrCat(method, " needs an admin token"))));
    EXPECT_OK(Check(path, {absl::StrCat("Bearer ", kAdmin)})) << method;
  }
  for (const char* method : {"GetServerInfo", "BuildVkc", "ForwardKinematics", "SolveIk", "Plan",
                             "Validate", "ListCache"}) {
    EXPECT_OK(
        Check(absl::StrCat("/automoma.v1.Planner/", method), {absl::StrCat("Bearer ", kUser)}))
        << method;
  }
}

TEST_F(AuthPolicyTest, WithoutAdminTokensUserTokensMayMutate) {
  const AuthPolicy users_only({Sha256Hex(kUser)}, {});
  const std::string header = absl::StrCat("Bearer ", kUser);
  EXPECT_OK(users_only.Check("/automoma.v1.Planner/LoadScene", {header}));
}

TEST(ConstantTimeEquals, ComparesWholeStrings) {
  EXPECT_TRUE(ConstantTimeEquals("abc", "abc"));
  EXPECT_FALSE(ConstantTimeEquals("abc", "abd"));
  EXPECT_FALSE(ConstantTimeEquals("abc", "ab"));
  EXPECT_TRUE(ConstantTimeEquals("", ""));
}

// ---------------------------------------------------------------- numeric ranges (defect 12)

struct RangeCase {
  std::string yaml;
  std::string message;
};

void PrintTo(const RangeCase& c, std::ostream* os) { *os << c.yaml; }

class ConfigRangeTest : public ::testing::TestWithParam<RangeCase> {};

TEST_P(ConfigRangeTest, OutOfRangeKeyIsRefusedNamingKeyValueAndRange) {
  EXPECT_THAT(ParseServerConfig(GetParam().yaml, "/etc/automoma/server.yaml"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr(GetParam().message)));
}

INSTANTIATE_TEST_SUITE_P(
    Keys, ConfigRangeTest,
    ::testing::Values(
        // Before: 1.8e19 bytes (-1 wrapped), 0 bytes (1e30 overflowed).
        RangeCase{"cache_budget_mb: -1\n",
                  "server.yaml:1: cache_budget_mb: -1 is out of range [0.01, 1048576]"},
        RangeCase{"cache_budget_mb: 0\n", "cache_budget_mb: 0 is out of range [0.01, 1048576]"},
        RangeCase{"cache_budget_mb: 1e30\n",
                  "cache_budget_mb: 1e30 is out of range [0.01, 1048576]"},
        RangeCase{"max_message_mb: 5000\n", "max_message_mb: 5000 is out of range [1, 2047]"},
        RangeCase{"worker_threads: 2000\n", "worker_threads: 2000 is out of range [0, 1024]"},
        RangeCase{"worker_threads: 99999999999\n",
                  "worker_threads: 99999999999 is out of range [0, 1024]"},
        RangeCase{"worker_threads: 1.5\n", "worker_threads: expected an integer, got '1.5'"},
        RangeCase{"max_batch_size: 0\n", "max_batch_size: 0 is out of range [1, 1048576]"},
        RangeCase{"solver_batch_size: -3\n", "solver_batch_size: -3 is out of range [1, 65536]"},
        RangeCase{"batch_wait_us: 1e12\n", "batch_wait_us: 1e12 is out of range [0, 1000000]"},
        RangeCase{"max_queued_items: 0\n", "max_queued_items: 0 is out of range [1, 16777216]"},
        RangeCase{"drain_grace_s: -1\n", "drain_grace_s: -1 is out of range [0, 3600]"},
        RangeCase{"drain_grace_s: .inf\n", "drain_grace_s: expected a number, got '.inf'"},
        RangeCase{"cache_budget_mb: lots\n", "cache_budget_mb: expected a number, got 'lots'"}));

TEST(ConfigRange, InRangeValuesConvertExactly) {
  ASSERT_OK_AND_ASSIGN(ServerConfig config,
                       ParseServerConfig("cache_budget_mb: 1048576\nmax_message_mb: 2047\n"
                                         "worker_threads: 1024\ndrain_grace_s: 3600\n",
                                         "test.yaml"));
  EXPECT_EQ(config.cache_budget_bytes, uint64_t{1} << 40);
  EXPECT_EQ(config.max_message_bytes, 2047 << 20);
  EXPECT_EQ(config.worker_threads, 1024);
  EXPECT_EQ(config.drain_grace_s, 3600);
}

TEST(ConfigRange, ParseNumberInRangeNamesTheFlag) {
  EXPECT_THAT(ParseNumberInRange("--cache-budget-mb", "-1", config_ranges::kCacheBudgetMb),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "--cache-budget-mb: -1 is out of range [0.01, 1048576]"));
  EXPECT_THAT(
      ParseNumberInRange("--threads", "abc", config_ranges::kWorkerThreads),
      StatusIs(absl::StatusCode::kInvalidArgument, "--threads: expected an integer, got 'abc'"));
  EXPECT_THAT(ParseNumberInRange("--grace-s", "nan", config_ranges::kDrainGraceS),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("finite")));
  ASSERT_OK_AND_ASSIGN(double v,
                       ParseNumberInRange("--grace-s", "2.5", config_ranges::kDrainGraceS));
  EXPECT_EQ(v, 2.5);
}

TEST(ConfigRange, ValidateChecksProgrammaticValuesToo) {
  ServerConfig config;
  config.cache_budget_bytes = 0;
  EXPECT_THAT(ValidateServerConfig(config),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("cache_budget_mb: 0 is out of range [0.01, 1048576]")));
  config = ServerConfig();
  config.max_queued_items = -1;
  EXPECT_THAT(ValidateServerConfig(config),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("max_queued_items: -1")));
}

// ---------------------------------------------------------------- TLS, auth, loopback

TEST(SecurityConfig, ParsesTlsAndAuthRelativeToTheConfigFile) {
  ASSERT_OK_AND_ASSIGN(
      ServerConfig config,
      ParseServerConfig("tls: {cert_file: certs/server.pem, key_file: /abs/server.key,\n"
                        "      client_ca_file: certs/ca.pem, require_client_cert: false}\n"
                        "auth: {tokens_file: tokens.txt, admin_tokens_file: admin.txt}\n"
                        "allow_insecure_remote: true\n",
                        "/etc/automoma/server.yaml"));
  EXPECT_EQ(config.tls.cert_file, "/etc/automoma/certs/server.pem");
  EXPECT_EQ(config.tls.key_file, "/abs/server.key");
  EXPECT_EQ(config.tls.client_ca_file, "/etc/automoma/certs/ca.pem");
  EXPECT_FALSE(config.tls.require_client_cert);
  EXPECT_EQ(config.auth.tokens_file, "/etc/automoma/tokens.txt");
  EXPECT_EQ(config.auth.admin_tokens_file, "/etc/automoma/admin.txt");
  EXPECT_TRUE(config.allow_insecure_remote);
  EXPECT_THAT(ParseServerConfig("tls: {cert: x}\n", "s.yaml"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("unknown key 'cert'")));
}

TEST(SecurityConfig, TheShippedConfigParsesAndValidates) {
  ASSERT_OK_AND_ASSIGN(ServerConfig config,
                       LoadServerConfig(std::string(AUTOMOMA_SOURCE_DIR) + "/configs/server.yaml"));
  EXPECT_FALSE(config.tls.enabled());
  EXPECT_FALSE(config.auth.enabled());
  EXPECT_OK(ValidateServerConfig(config));
}

TEST(SecurityConfig, LoopbackAddresses) {
  for (const char* address : {"127.0.0.1:50051", "127.8.9.10:1", "localhost:0", "LOCALHOST:1",
                              "[::1]:50051", "[::ffff:127.0.0.1]:1", "unix:/tmp/automoma.sock"}) {
    EXPECT_TRUE(IsLoopbackAddress(address)) << address;
  }
  for (const char* address : {"0.0.0.0:50051", "[::]:50051", "10.0.0.5:50051", "128.0.0.1:1",
                              "[2001:db8::1]:1", "planner.internal:50051", "[::ffff:10.0.0.1]:1"}) {
    EXPECT_FALSE(IsLoopbackAddress(address)) << address;
  }
}

TEST(SecurityConfig, PlaintextOnANonLoopbackAddressNeedsAllowInsecureRemote) {
  for (const char* address : {"0.0.0.0:0", "[::]:0"}) {
    ServerConfig config;
    config.listen_address = address;
    EXPECT_THAT(ValidateServerConfig(config),
                StatusIs(absl::StatusCode::kInvalidArgument,
                         HasSubstr("is not a loopback address and TLS is off")))
        << address;
    config.allow_insecure_remote = true;
    EXPECT_OK(ValidateServerConfig(config)) << address;
  }
}

TEST(SecurityConfig, TlsFilesArePairedReadableAndPem) {
  TempDir dir;
  const std::string cert = Write(dir, "cert.pem", "-----BEGIN CERTIFICATE-----\nx\n");
  const std::string key = Write(dir, "key.pem", "-----BEGIN PRIVATE KEY-----\nx\n");
  ServerConfig config;
  config.tls.cert_file = cert;
  EXPECT_THAT(ValidateServerConfig(config),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("go together")));
  config.tls = TlsConfig();
  config.tls.client_ca_file = cert;
  EXPECT_THAT(ValidateServerConfig(config),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("tls.client_ca_file (--tls-client-ca, mTLS) needs")));
  config.tls.cert_file = cert;
  config.tls.key_file = key;
  EXPECT_OK(ValidateServerConfig(config));
  config.listen_address = "0.0.0.0:0";  // TLS on: any address
  EXPECT_OK(ValidateServerConfig(config));
  config.tls.key_file = cert;
  EXPECT_THAT(ValidateServerConfig(config),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("tls.key_file")));
  config.tls.key_file = (dir / "absent.pem").string();
  EXPECT_THAT(ValidateServerConfig(config),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("tls.key_file")));
}

TEST(SecurityConfig, TokenFilesAreCheckedAtValidation) {
  TempDir dir;
  ServerConfig config;
  config.auth.tokens_file = Write(dir, "empty", "\n");
  EXPECT_THAT(ValidateServerConfig(config),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("has no tokens")));
  config.auth.tokens_file = Write(dir, "ok", absl::StrCat(kUser, "\n"));
  config.auth.admin_tokens_file = (dir / "absent").string();
  EXPECT_THAT(ValidateServerConfig(config),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("auth.admin_tokens_file")));
}

// ---------------------------------------------------------------- metric labels (defect 10)

TEST(MethodLabel, KnownMethodsKeepTheirNameOthersFoldIntoUnknown) {
  EXPECT_EQ(ShortMethodName("/automoma.v1.Planner/Plan"), "Plan");
  EXPECT_EQ(ShortMethodName("/automoma.v1.Planner/GenerateDataset"), "GenerateDataset");
  EXPECT_EQ(ShortMethodName("/grpc.health.v1.Health/Check"), "/grpc.health.v1.Health/Check");
  EXPECT_EQ(ShortMethodName("/automoma.v1.Planner/NoSuchRpc"), "unknown");
  EXPECT_EQ(ShortMethodName("/bogus.Service/Method42"), "unknown");
  EXPECT_EQ(ShortMethodName(nullptr), "unknown");
}

}  // namespace
}  // namespace automoma::server
