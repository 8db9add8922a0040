// automoma-server: the AutoMoMa planning service.
//   automoma-server --config configs/server.yaml [--listen 127.0.0.1:50051] ...
// SIGINT/SIGTERM drain in-flight calls (up to --grace-s) and exit 0.

#include <signal.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>

#include "absl/strings/str_cat.h"
#include "engine/common/version.h"
#include "server/config.h"
#include "server/logging.h"
#include "server/server.h"

using automoma::server::Log;
using automoma::server::LogLevel;

namespace {

// A numeric flag: parsed as text and range-checked before any conversion
// (CLI11's own int/double parsing would let -1 wrap around in a uint64_t or
// 1e30 overflow an int). The ranges are config.h's config_ranges::, shared with the
// config keys.
struct NumericFlag {
  const char* name;  // "--threads"
  const char* help;
  automoma::server::NumericRange range;
  // Stores the checked value (integral and in range for integer flags).
  std::function<void(automoma::server::ServerConfig&, double)> apply;
  std::string text{};  // as given
};

int ConfigError(const absl::Status& status) {
  std::fprintf(stderr, "automoma-server: config error: %s\n",
               std::string(status.message()).c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  namespace config_ranges = automoma::server::config_ranges;
  using Config = automoma::server::ServerConfig;
  CLI::App app{"AutoMoMa planning service"};
  std::string config_path, listen, metrics, log_level, port_file;
  std::string batching, require_client_cert;
  std::string tls_cert, tls_key, tls_client_ca, tokens_file, admin_tokens_file;
  bool allow_insecure_remote = false;
  std::vector<std::string> asset_roots;
  std::vector<NumericFlag> numeric = {
      {"--threads", "Worker threads (0 = all cores)", config_ranges::kWorkerThreads,
       [](Config& c, double v) { c.worker_threads = static_cast<int>(v); }},
      {"--cache-budget-mb", "Memory budget of all caches, MiB", config_ranges::kCacheBudgetMb,
       [](Config& c, double v) { c.cache_budget_bytes = static_cast<uint64_t>(v * (1 << 20)); }},
      {"--max-message-mb", "Largest gRPC message, MiB", config_ranges::kMaxMessageMb,
       [](Config& c, double v) { c.max_message_bytes = static_cast<int>(v * (1 << 20)); }},
      {"--max-batch", "Largest batch per request, items", config_ranges::kMaxBatchSize,
       [](Config& c, double v) { c.max_batch_size = static_cast<int>(v); }},
      {"--solver-batch", "Goals per engine call when batching", config_ranges::kSolverBatchSize,
       [](Config& c, double v) { c.solver_batch_size = static_cast<int>(v); }},
      {"--batch-wait-us", "Longest wait of a partial batch, µs", config_ranges::kBatchWaitUs,
       [](Config& c, double v) { c.batch_wait_us = static_cast<int>(v); }},
      {"--max-queued", "Most items waiting in the batching queues", config_ranges::kMaxQueuedItems,
       [](Config& c, double v) { c.max_queued_items = static_cast<int>(v); }},
      {"--max-inflight", "Most unbatched calls at once (0 = 4 x threads)",
       config_ranges::kMaxInflightCalls,
       [](Config& c, double v) { c.max_inflight_calls = static_cast<int>(v); }},
      {"--max-concurrent-jobs", "Most GenerateDataset jobs at once",
       config_ranges::kMaxConcurrentJobs,
       [](Config& c, double v) { c.max_concurrent_jobs = static_cast<int>(v); }},
      {"--grace-s", "Drain grace period on SIGTERM, s", config_ranges::kDrainGraceS,
       [](Config& c, double v) { c.drain_grace_s = v; }},
  };
  app.add_option("--config", config_path, "Server config YAML (configs/server.yaml)");
  // The last --listen / --metrics wins, so a wrapper's defaults can be overridden.
  app.add_option("--listen", listen, "gRPC listen address host:port (port 0 = ephemeral)")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  app.add_option("--metrics", metrics, "Prometheus /metrics address host:port, or 'off'")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  app.add_option("--asset-root", asset_roots,
                 "Allowed asset root folder (repeatable; replaces the config's)");
  for (NumericFlag& flag : numeric) {
    app.add_option(flag.name, flag.text,
                   absl::StrCat(flag.help, "; ", automoma::server::FormatRange(flag.range)))
        ->type_name(flag.range.integer ? "INT" : "NUMBER");
  }
  app.add_option("--batching", batching, "Dynamic batching across calls: on or off")
      ->check(CLI::IsMember({"on", "off"}));
  app.add_option("--log-level", log_level, "debug, info, warning, error");
  app.add_option("--port-file", port_file,
                 "Write '<grpc port> <metrics port>' here once listening");
  app.add_option("--tls-cert", tls_cert, "PEM certificate chain: serve gRPC over TLS");
  app.add_option("--tls-key", tls_key, "PEM private key of --tls-cert");
  app.add_option("--tls-client-ca", tls_client_ca,
                 "PEM CA of client certificates: mutual TLS (needs --tls-cert)");
  app.add_option("--require-client-cert", require_client_cert,
                 "With --tls-client-ca: on (default) refuses clients without a certificate, "
                 "off verifies one only when sent")
      ->check(CLI::IsMember({"on", "off"}));
  app.add_option("--tokens-file", tokens_file,
                 "Bearer tokens, one per line: every RPC but health and reflection needs one");
  app.add_option("--admin-tokens-file", admin_tokens_file,
                 "Admin bearer tokens: only they may LoadRobot/LoadObject/LoadScene, Evict, "
                 "GenerateDataset");
  app.add_flag("--allow-insecure-remote", allow_insecure_remote,
               "Allow plaintext gRPC on a non-loopback --listen address");
  app.set_version_flag("--version", std::string(automoma::kVersion));
  CLI11_PARSE(app, argc, argv);

  Config config;
  if (!config_path.empty()) {
    auto loaded = automoma::server::LoadServerConfig(config_path);
    if (!loaded.ok()) return ConfigError(loaded.status());
    config = *std::move(loaded);
  }
  for (const NumericFlag& flag : numeric) {
    if (app.count(flag.name) == 0) continue;
    auto value = automoma::server::ParseNumberInRange(flag.name, flag.text, flag.range);
    if (!value.ok()) return ConfigError(value.status());
    flag.apply(config, *value);
  }
  if (app.count("--listen")) config.listen_address = listen;
  if (app.count("--metrics")) config.metrics_address = (metrics == "off") ? "" : metrics;
  if (app.count("--asset-root")) config.asset_roots = asset_roots;
  if (app.count("--batching")) config.batching = batching == "on";
  if (app.count("--port-file")) config.port_file = port_file;
  if (app.count("--tls-cert")) config.tls.cert_file = tls_cert;
  if (app.count("--tls-key")) config.tls.key_file = tls_key;
  if (app.count("--tls-client-ca")) config.tls.client_ca_file = tls_client_ca;
  if (app.count("--require-client-cert"))
    config.tls.require_client_cert = require_client_cert == "on";
  if (app.count("--tokens-file")) config.auth.tokens_file = tokens_file;
  if (app.count("--admin-tokens-file")) config.auth.admin_tokens_file = admin_tokens_file;
  if (allow_insecure_remote) config.allow_insecure_remote = true;
  if (app.count("--log-level")) {
    auto level = automoma::server::ParseLogLevel(log_level);
    if (!level.ok()) {
      std::fprintf(stderr, "automoma-server: %s\n", std::string(level.status().message()).c_str());
      return 2;
    }
    config.log_level = *level;
  }
  if (auto status = automoma::server::ValidateServerConfig(config); !status.ok()) {
    return ConfigError(status);
  }
  automoma::server::SetLogLevel(config.log_level);

  // Block the stop signals in every thread (gRPC's threads inherit the mask);
  // the main thread waits for them with sigwait.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  auto server = automoma::server::PlanningServer::Start(config);
  if (!server.ok()) {
    Log(LogLevel::kError, "start failed", {{"error", std::string(server.status().message())}});
    return 1;
  }
  const int grpc_port = (*server)->grpc_port();
  const int metrics_port = (*server)->metrics_port();
  if (!config.port_file.empty()) {
    // Written to a temporary name and renamed, so readers never see half a file.
    const std::string tmp = config.port_file + ".tmp";
    { std::ofstream(tmp) << grpc_port << " " << metrics_port << "\n"; }
    std::rename(tmp.c_str(), config.port_file.c_str());
  }
  const std::string host = config.listen_address.substr(0, config.listen_address.rfind(':'));
  Log(LogLevel::kInfo, "listening",
      {{"address", absl::StrCat(host, ":", grpc_port)},
       {"metrics", metrics_port ? absl::StrCat("http://",
                                               config.metrics_address.substr(
                                                   0, config.metrics_address.rfind(':')),
                                               ":", metrics_port, "/metrics")
                                : "off"},
       {"tls", !config.tls.enabled()               ? "off"
               : config.tls.client_ca_file.empty() ? "on"
                                                   : "mutual"},
       {"auth", !config.auth.enabled()                  ? "off"
                : config.auth.admin_tokens_file.empty() ? "tokens"
                                                        : "tokens+admin"},
       {"version", std::string(automoma::kVersion)},
       {"threads", absl::StrCat((*server)->worker_threads())}});

  int signal_number = 0;
  sigwait(&stop_signals, &signal_number);
  Log(LogLevel::kInfo, "signal", {{"signal", signal_number == SIGINT ? "SIGINT" : "SIGTERM"}});
  (*server)->Drain(config.drain_grace_s);
  server->reset();
  return 0;
}
