// TLS, mutual TLS and bearer tokens end to end (issue #14 "Security
// features"), the listen-address rule, range-checked flags (defect 12) and
// folded metric labels (defect 10): the real server binary over real
// sockets, with a CA, server and client certificates made by openssl in a
// temporary folder at test time.

#include <grpcpp/generic/generic_stub.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <condition_variable>
#include <fstream>
#include <mutex>
#include <sstream>

#include "client/client.h"
#include "client/http_get.h"
#include "tests/common/run_command.h"
#include "tests/common/status_matchers.h"
#include "tests/common/temp_dir.h"
#include "tests/service/server_process.h"

namespace automoma {
namespace {

using ::automoma::testing::RunCommand;
using ::automoma::testing::RunServerToExit;
using ::automoma::testing::ServerProcess;
using ::automoma::testing::StatusIs;
using ::automoma::testing::TempDir;
using ::testing::HasSubstr;
using ::testing::Not;

constexpr char kUserToken[] = "user-0123456789abcdef0123456789";
constexpr char kAdminToken[] = "admin-0123456789abcdef012345678";

// A test PKI: a CA, a server certificate for 127.0.0.1 / localhost and a
// client certificate signed by it, and a second CA with its own client
// certificate (trusted by no server here).
class Pki {
 public:
  static const Pki& Get() {
    static const Pki pki;  // once per test binary; its folder is removed at exit
    return pki;
  }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  const std::string& error() const { return error_; }

 private:
  Pki() {
    std::ofstream(dir_ / "ca.cnf") << "[req]\ndistinguished_name = dn\nx509_extensions = v3_ca\n"
                                      "prompt = no\n[dn]\nCN = automoma-test-ca\n[v3_ca]\n"
                                      "basicConstraints = critical,CA:TRUE\n"
                                      "keyUsage = critical,keyCertSign,cRLSign\n"
                                      "subjectKeyIdentifier = hash\n";
    std::ofstream(dir_ / "leaf.cnf")
        << "[req]\ndistinguished_name = dn\nprompt = no\n[dn]\nCN = localhost\n"
           "[server]\nbasicConstraints = CA:FALSE\nextendedKeyUsage = serverAuth\n"
           "subjectAltName = IP:127.0.0.1,DNS:localhost\n"
           "[client]\nbasicConstraints = CA:FALSE\nextendedKeyUsage = clientAuth\n";
    const std::string ec = " -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes ";
    auto ca = [&](const std::string& name) {
      return "openssl req -x509 -config ca.cnf" + ec + "-keyout " + name + ".key -out " + name +
             ".pem -days 2";
    };
    auto leaf = [&](const std::string& name, const std::string& ca_name,
                    const std::string& extensions, const std::string& cn) {
      return "openssl req -new -config leaf.cnf -subj /CN=" + cn + ec + "-keyout " + name +
             ".key -out " + name + ".csr && openssl x509 -req -in " + name + ".csr -CA " + ca_name +
             ".pem -CAkey " + ca_name + ".key -CAcreateserial -days 2 -extfile leaf.cnf" +
             " -extensions " + extensions + " -out " + name + ".pem";
    };
    const std::string script = "cd '" + dir_.string() + "' && " + ca("ca") + " && " +
                               leaf("server", "ca", "server", "localhost") + " && " +
                               leaf("client", "ca", "client", "client") + " && " + ca("other_ca") +
                               " && " + leaf("other_client", "other_ca", "client", "intruder");
    const auto result = RunCommand("(" + script + ")");
    if (result.exit_code != 0) error_ = "openssl failed: " + result.output;
    std::ofstream(dir_ / "tokens") << "# users\n" << kUserToken << "\n";
    std::ofstream(dir_ / "admin_tokens") << kAdminToken << "\n";
    ::chmod(Path("tokens").c_str(), 0600);
    ::chmod(Path("admin_tokens").c_str(), 0600);
  }

  TempDir dir_{"automoma_pki"};
  std::string error_;
};

ClientTlsOptions Tls(bool client_cert = false, const std::string& client = "client") {
  const Pki& pki = Pki::Get();
  auto tls = LoadClientTls(pki.Path("ca.pem"), client_cert ? pki.Path(client + ".pem") : "",
                           client_cert ? pki.Path(client + ".key") : "");
  EXPECT_OK(tls.status());
  return tls.ok() ? *tls : ClientTlsOptions();
}

ClientOptions Options(const ServerProcess& server, ClientTlsOptions tls = {},
                      std::string token = "") {
  return ClientOptions{.address = server.grpc_address(),
                       .deadline_s = 10,
                       .max_attempts = 1,
                       .initial_backoff_s = 0.05,
                       .max_message_bytes = 64 << 20,
                       .tls = std::move(tls),
                       .bearer_token = std::move(token)};
}

std::vector<std::string> TlsArgs() {
  const Pki& pki = Pki::Get();
  return {"--tls-cert", pki.Path("server.pem"), "--tls-key", pki.Path("server.key")};
}

std::vector<std::string> TokenArgs() {
  const Pki& pki = Pki::Get();
  return {"--tokens-file", pki.Path("tokens"), "--admin-tokens-file", pki.Path("admin_tokens")};
}

std::vector<std::string> Concat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// Sum of the samples of `name` whose label text contains `label_part`, and
// how many such series there are.
std::pair<double, int> Samples(const std::string& body, const std::string& name,
                               const std::string& label_part) {
  std::istringstream lines(body);
  double sum = 0;
  int series = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind(name + "{", 0) != 0 || line.find(label_part) == std::string::npos) continue;
    sum += std::stod(line.substr(line.rfind(' ') + 1));
    ++series;
  }
  return {sum, series};
}

// An empty serialized message for raw (generic) calls.
grpc::ByteBuffer EmptyMessage() {
  grpc::Slice empty("", 0);
  return grpc::ByteBuffer(&empty, 1);
}

class TlsAuthTest : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_EQ(Pki::Get().error(), ""); }
};

// ---------------------------------------------------------------- TLS

TEST_F(TlsAuthTest, TlsCallWithTheCaSucceedsAndPlaintextOrUntrustedClientsFail) {
  ServerProcess server(TlsArgs());
  ASSERT_TRUE(server.started()) << server.error();
  Client tls(Options(server, Tls()));
  ASSERT_OK(tls.GetServerInfo().status());
  ASSERT_OK_AND_ASSIGN(HealthState health, tls.CheckHealth());
  EXPECT_EQ(health, HealthState::kServing);

  Client plaintext(Options(server));
  EXPECT_THAT(plaintext.GetServerInfo(), StatusIs(absl::StatusCode::kUnavailable, ::testing::_));
  ClientTlsOptions system_roots;
  system_roots.enabled = true;  // the test CA is not among them
  Client untrusted(Options(server, system_roots));
  EXPECT_THAT(untrusted.GetServerInfo(), StatusIs(absl::StatusCode::kUnavailable, ::testing::_));
  ClientTlsOptions wrong_name = Tls();
  wrong_name.server_name = "planner.example.com";  // not in the certificate's SAN
  Client mismatch(Options(server, wrong_name));
  EXPECT_THAT(mismatch.GetServerInfo(), StatusIs(absl::StatusCode::kUnavailable, ::testing::_));
  wrong_name.server_name = "localhost";
  Client by_name(Options(server, wrong_name));
  EXPECT_OK(by_name.GetServerInfo().status());
}

TEST_F(TlsAuthTest, MutualTlsNeedsAClientCertificateFromTheClientCa) {
  ServerProcess server(Concat(TlsArgs(), {"--tls-client-ca", Pki::Get().Path("ca.pem")}));
  ASSERT_TRUE(server.started()) << server.error();
  Client without_cert(Options(server, Tls()));
  EXPECT_THAT(without_cert.GetServerInfo(), StatusIs(absl::StatusCode::kUnavailable, ::testing::_));
  Client intruder(Options(server, Tls(/*client_cert=*/true, "other_client")));
  EXPECT_THAT(intruder.GetServerInfo(), StatusIs(absl::StatusCode::kUnavailable, ::testing::_));
  Client with_cert(Options(server, Tls(/*client_cert=*/true)));
  EXPECT_OK(with_cert.GetServerInfo().status());
}

TEST_F(TlsAuthTest, OptionalClientCertificateIsVerifiedOnlyWhenSent) {
  ServerProcess server(Concat(
      TlsArgs(), {"--tls-client-ca", Pki::Get().Path("ca.pem"), "--require-client-cert", "off"}));
  ASSERT_TRUE(server.started()) << server.error();
  Client without_cert(Options(server, Tls()));
  EXPECT_OK(without_cert.GetServerInfo().status());
  Client intruder(Options(server, Tls(/*client_cert=*/true, "other_client")));
  EXPECT_THAT(intruder.GetServerInfo(), StatusIs(absl::StatusCode::kUnavailable, ::testing::_));
}

// ---------------------------------------------------------------- bearer tokens

TEST_F(TlsAuthTest, TokensAreCheckedBeforeAnyHandlerAndHealthStaysOpen) {
  ServerProcess server(TokenArgs());
  ASSERT_TRUE(server.started()) << server.error();
  Client none(Options(server));
  EXPECT_THAT(none.GetServerInfo(),
              StatusIs(absl::StatusCode::kUnauthenticated, HasSubstr("Bearer <token>")));
  ASSERT_OK_AND_ASSIGN(HealthState health, none.CheckHealth());
  EXPECT_EQ(health, HealthState::kServing);
  Client wrong(Options(server, {}, "wrong-0123456789abcdef0123456789"));
  EXPECT_THAT(wrong.GetServerInfo(),
              StatusIs(absl::StatusCode::kUnauthenticated, HasSubstr("unknown bearer token")));
  Client user(Options(server, {}, kUserToken));
  EXPECT_OK(user.GetServerInfo().status());
  EXPECT_OK(user.ListCache().status());

  // An unknown method: refused without a token, UNIMPLEMENTED with one.
  auto channel = grpc::CreateChannel(server.grpc_address(), grpc::InsecureChannelCredentials());
  grpc::GenericStub stub(channel);
  auto call = [&](const std::string& token) {
    grpc::ClientContext context;
    if (!token.empty()) context.AddMetadata("authorization", "Bearer " + token);
    grpc::ByteBuffer request = EmptyMessage(), response;
    std::mutex mu;
    std::condition_variable cv;
    std::optional<grpc::Status> status;
    stub.UnaryCall(&context, "/no.Such/Method", grpc::StubOptions(), &request, &response,
                   [&](grpc::Status s) {
                     std::lock_guard lock(mu);
                     status = s;
                     cv.notify_all();
                   });
    std::unique_lock lock(mu);
    cv.wait(lock, [&] { return status.has_value(); });
    return status->error_code();
  };
  EXPECT_EQ(call(""), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(call(kUserToken), grpc::StatusCode::UNIMPLEMENTED);

  ASSERT_OK_AND_ASSIGN(std::string metrics, HttpGet(server.metrics_address(), "/metrics"));
  EXPECT_EQ(Samples(metrics, "automoma_auth_rejections_total", "UNAUTHENTICATED").first, 3);
  // Refused calls never reached a handler or the RPC interceptor.
  EXPECT_EQ(Samples(metrics, "automoma_rpc_requests_total", "UNAUTHENTICATED").second, 0);
}

TEST_F(TlsAuthTest, MutatingRpcsNeedAnAdminToken) {
  ServerProcess server(Concat(TokenArgs(), {"--asset-root", "/"}));
  ASSERT_TRUE(server.started()) << server.error();
  const InlineAsset scene{
      .text =
          "name: auth_test\nbounds: {min: [-1, -1, -0.1], max: [1, 1, 1]}\nelements:\n"
          "  - {name: floor, type: box, size: [2, 2, 0.05], xyz: [0, 0, -0.025]}\n"};
  Client user(Options(server, {}, kUserToken));
  EXPECT_THAT(user.LoadScene(scene, 0.1),
              StatusIs(absl::StatusCode::kPermissionDenied, HasSubstr("LoadScene needs an admin")));
  EXPECT_THAT(user.EvictAll(), StatusIs(absl::StatusCode::kPermissionDenied, ::testing::_));
  Client admin(Options(server, {}, kAdminToken));
  ASSERT_OK_AND_ASSIGN(auto loaded, admin.LoadScene(scene, 0.1));
  EXPECT_FALSE(loaded.scene_id().empty());
  // The admin token is a user token too; the user sees what the admin loaded.
  ASSERT_OK_AND_ASSIGN(auto entries, user.ListCache("scene"));
  EXPECT_EQ(entries.size(), 1u);
  ASSERT_OK_AND_ASSIGN(std::string metrics, HttpGet(server.metrics_address(), "/metrics"));
  EXPECT_EQ(Samples(metrics, "automoma_auth_rejections_total", "PERMISSION_DENIED").first, 2);
}

// ---------------------------------------------------------------- CLI

TEST_F(TlsAuthTest, CliConnectsWithTlsCaAndTokenFile) {
  const Pki& pki = Pki::Get();
  ServerProcess server(Concat(TlsArgs(), TokenArgs()));
  ASSERT_TRUE(server.started()) << server.error();
  const std::string base = "--server " + server.grpc_address() + " --tls-ca " + pki.Path("ca.pem");
  auto ok = testing::RunCli(base + " --token-file " + pki.Path("tokens") + " info");
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_THAT(ok.output, HasSubstr("\"version\""));
  auto no_token = testing::RunCli(base + " info");
  EXPECT_EQ(no_token.exit_code, 1) << no_token.output;
  EXPECT_THAT(no_token.output, HasSubstr("UNAUTHENTICATED"));
  auto health = testing::RunCli(base + " health");
  EXPECT_EQ(health.exit_code, 0) << health.output;
  auto by_env = RunCommand(std::string("AUTOMOMA_TOKEN=") + kUserToken + " " + AUTOMOMA_BINARY_DIR +
                           "/bin/automoma " + base + " cache");
  EXPECT_EQ(by_env.exit_code, 0) << by_env.output;
  auto user_evicts = testing::RunCli(base + " --token-file " + pki.Path("tokens") + " evict --all");
  EXPECT_EQ(user_evicts.exit_code, 1) << user_evicts.output;
  EXPECT_THAT(user_evicts.output, HasSubstr("PERMISSION_DENIED"));
  auto admin_evicts =
      testing::RunCli(base + " --token-file " + pki.Path("admin_tokens") + " evict --all");
  EXPECT_EQ(admin_evicts.exit_code, 0) << admin_evicts.output;
  auto plaintext = testing::RunCli("--server " + server.grpc_address() + " --token-file " +
                                   pki.Path("tokens") + " --timeout 2 info");
  EXPECT_EQ(plaintext.exit_code, 1) << plaintext.output;
  EXPECT_THAT(plaintext.output, HasSubstr("UNAVAILABLE"));
  auto missing = testing::RunCli(base + " --token-file /definitely/not/here info");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_THAT(missing.output, HasSubstr("cannot read token file '/definitely/not/here'"));
}

// ---------------------------------------------------------------- listen address

TEST_F(TlsAuthTest, PlaintextOnEveryInterfaceIsRefusedUnlessAllowed) {
  for (const char* address : {"0.0.0.0:0", "[::]:0"}) {
    const auto refused = RunServerToExit({"--listen", address, "--metrics", "off"});
    EXPECT_EQ(refused.exit_code, 2) << address;
    EXPECT_THAT(refused.stderr_text, HasSubstr("is not a loopback address and TLS is off"));
    EXPECT_THAT(refused.stderr_text, HasSubstr("--allow-insecure-remote"));
  }
  ServerProcess allowed({"--listen", "0.0.0.0:0", "--allow-insecure-remote"});
  ASSERT_TRUE(allowed.started()) << allowed.error();
  Client client(Options(allowed));
  EXPECT_OK(client.GetServerInfo().status());
  ServerProcess with_tls(Concat(TlsArgs(), {"--listen", "0.0.0.0:0"}));
  ASSERT_TRUE(with_tls.started()) << with_tls.error();
  Client tls_client(Options(with_tls, Tls()));
  EXPECT_OK(tls_client.GetServerInfo().status());
}

TEST_F(TlsAuthTest, BadSecurityFlagsExitTwoWithTheReason) {
  const Pki& pki = Pki::Get();
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"--tls-cert", pki.Path("server.pem")}, "go together"},
      {{"--tls-client-ca", pki.Path("ca.pem")}, "needs tls.cert_file and tls.key_file"},
      {{"--tls-cert", "/no/cert.pem", "--tls-key", pki.Path("server.key")},
       "cannot read tls.cert_file '/no/cert.pem'"},
      {{"--tls-cert", pki.Path("server.key"), "--tls-key", pki.Path("server.key")},
       "tls.cert_file '" + pki.Path("server.key") + "' is not PEM"},
      {{"--tokens-file", pki.Path("ca.cnf")}, "auth.tokens_file"},
      {{"--tokens-file", "/no/tokens"}, "cannot read auth.tokens_file"},
  };
  for (const Case& c : cases) {
    const auto result = RunServerToExit(Concat(c.args, {"--metrics", "off"}));
    EXPECT_EQ(result.exit_code, 2) << c.message << ": " << result.stderr_text;
    EXPECT_THAT(result.stderr_text, HasSubstr(c.message));
  }
}

// ---------------------------------------------------------------- numeric flags (defect 12)

TEST_F(TlsAuthTest, OutOfRangeNumericFlagsExitTwoNamingFlagValueAndRange) {
  struct Case {
    std::string flag, value, message;
  };
  const std::vector<Case> cases = {
      // Before: -1 started with a budget of 1.8e19 bytes, 0 and 1e30 with 0;
      // --max-message-mb 5000 was refused as "must be > 0".
      {"--cache-budget-mb", "-1", "--cache-budget-mb: -1 is out of range [0.01, 1048576]"},
      {"--cache-budget-mb", "0", "--cache-budget-mb: 0 is out of range [0.01, 1048576]"},
      {"--cache-budget-mb", "1e30", "--cache-budget-mb: 1e30 is out of range [0.01, 1048576]"},
      {"--max-message-mb", "5000", "--max-message-mb: 5000 is out of range [1, 2047]"},
      {"--threads", "2000", "--threads: 2000 is out of range [0, 1024]"},
      {"--threads", "1.5", "--threads: expected an integer, got '1.5'"},
      {"--threads", "many", "--threads: expected an integer, got 'many'"},
      {"--max-batch", "1e10", "--max-batch: 1e10 is out of range [1, 1048576]"},
      {"--solver-batch", "0", "--solver-batch: 0 is out of range [1, 65536]"},
      {"--batch-wait-us", "-5", "--batch-wait-us: -5 is out of range [0, 1000000]"},
      {"--max-queued", "4294967296", "--max-queued: 4294967296 is out of range [1, 16777216]"},
      {"--grace-s", "-1", "--grace-s: -1 is out of range [0, 3600]"},
      {"--grace-s", "inf", "--grace-s: expected a finite number, got 'inf'"},
  };
  for (const Case& c : cases) {
    const auto result = RunServerToExit({c.flag, c.value, "--metrics", "off"});
    EXPECT_EQ(result.exit_code, 2) << c.flag << " " << c.value << ": " << result.stderr_text;
    EXPECT_THAT(result.stderr_text, HasSubstr(c.message)) << c.flag << " " << c.value;
  }
}

// ---------------------------------------------------------------- metric labels (defect 10)

TEST_F(TlsAuthTest, BogusMethodNamesFoldIntoOneUnknownSeries) {
  ServerProcess server;
  ASSERT_TRUE(server.started()) << server.error();
  auto channel = grpc::CreateChannel(server.grpc_address(), grpc::InsecureChannelCredentials());
  grpc::GenericStub stub(channel);
  constexpr int kCalls = 100;
  std::mutex mu;
  std::condition_variable cv;
  int done = 0, unimplemented = 0;
  std::vector<std::unique_ptr<grpc::ClientContext>> contexts;
  std::vector<grpc::ByteBuffer> requests(kCalls, EmptyMessage()), responses(kCalls);
  for (int i = 0; i < kCalls; ++i) {
    contexts.push_back(std::make_unique<grpc::ClientContext>());
    stub.UnaryCall(contexts.back().get(), "/bogus.Service/Method" + std::to_string(i),
                   grpc::StubOptions(), &requests[i], &responses[i], [&](grpc::Status s) {
                     std::lock_guard lock(mu);
                     ++done;
                     unimplemented += s.error_code() == grpc::StatusCode::UNIMPLEMENTED;
                     cv.notify_all();
                   });
  }
  {
    std::unique_lock lock(mu);
    cv.wait(lock, [&] { return done == kCalls; });
  }
  EXPECT_EQ(unimplemented, kCalls);
  ASSERT_OK_AND_ASSIGN(std::string metrics, HttpGet(server.metrics_address(), "/metrics"));
  EXPECT_THAT(metrics, Not(HasSubstr("bogus")));
  const auto [count, series] =
      Samples(metrics, "automoma_rpc_requests_total", "method=\"unknown\"");
  EXPECT_EQ(series, 1);
  EXPECT_EQ(count, kCalls);
  EXPECT_EQ(Samples(metrics, "automoma_rpc_latency_seconds_count", "method=\"unknown\"").second, 1);
}

}  // namespace
}  // namespace automoma
