// automoma-server: the AutoMoMa planning service.
//   automoma-server --config configs/server.yaml [--listen 127.0.0.1:50051] ...
// SIGINT/SIGTERM drain in-flight calls (up to --grace-s) and exit 0.

#include <signal.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "absl/strings/str_cat.h"
#include "engine/common/version.h"
#include "server/config.h"
#include "server/logging.h"
#include "server/server.h"

using automoma::server::Log;
using automoma::server::LogLevel;

int main(int argc, char** argv) {
  CLI::App app{"AutoMoMa planning service"};
  std::string config_path, listen, metrics, log_level, port_file;
  int threads = 0, max_batch = 0, solver_batch = 0, batch_wait_us = 0, max_queued = 0,
      max_inflight = 0;
  std::string batching;
  double cache_mb = 0, max_message_mb = 0, grace_s = 0;
  std::vector<std::string> asset_roots;
  app.add_option("--config", config_path, "Server config YAML (configs/server.yaml)");
  app.add_option("--listen", listen, "gRPC listen address host:port (port 0 = ephemeral)");
  app.add_option("--metrics", metrics, "Prometheus /metrics address host:port, or 'off'");
  app.add_option("--threads", threads, "Worker threads (0 = all cores)");
  app.add_option("--asset-root", asset_roots,
                 "Allowed asset root folder (repeatable; replaces the config's)");
  app.add_option("--cache-budget-mb", cache_mb, "Memory budget of all caches, MiB");
  app.add_option("--max-message-mb", max_message_mb, "Largest gRPC message, MiB");
  app.add_option("--max-batch", max_batch, "Largest batch per request, items");
  app.add_option("--batching", batching, "Dynamic batching across calls: on or off")
      ->check(CLI::IsMember({"on", "off"}));
  app.add_option("--solver-batch", solver_batch, "Goals per engine call when batching");
  app.add_option("--batch-wait-us", batch_wait_us, "Longest wait of a partial batch, µs");
  app.add_option("--max-queued", max_queued, "Most items waiting in the batching queues");
  app.add_option("--max-inflight", max_inflight,
                 "Most unbatched calls running at once (0 = 4 × worker threads)");
  app.add_option("--grace-s", grace_s, "Drain grace period on SIGTERM, s");
  app.add_option("--log-level", log_level, "debug, info, warning, error");
  app.add_option("--port-file", port_file,
                 "Write '<grpc port> <metrics port>' here once listening");
  app.set_version_flag("--version", std::string(automoma::kVersion));
  CLI11_PARSE(app, argc, argv);

  automoma::server::ServerConfig config;
  if (!config_path.empty()) {
    auto loaded = automoma::server::LoadServerConfig(config_path);
    if (!loaded.ok()) {
      std::fprintf(stderr, "automoma-server: config error: %s\n",
                   std::string(loaded.status().message()).c_str());
      return 2;
    }
    config = *std::move(loaded);
  }
  if (app.count("--listen")) config.listen_address = listen;
  if (app.count("--metrics")) config.metrics_address = (metrics == "off") ? "" : metrics;
  if (app.count("--threads")) config.worker_threads = threads;
  if (app.count("--asset-root")) config.asset_roots = asset_roots;
  if (app.count("--cache-budget-mb"))
    config.cache_budget_bytes = static_cast<uint64_t>(cache_mb * (1 << 20));
  if (app.count("--max-message-mb"))
    config.max_message_bytes = static_cast<int>(max_message_mb * (1 << 20));
  if (app.count("--max-batch")) config.max_batch_size = max_batch;
  if (app.count("--grace-s")) config.drain_grace_s = grace_s;
  if (app.count("--batching")) config.batching = batching == "on";
  if (app.count("--solver-batch")) config.solver_batch_size = solver_batch;
  if (app.count("--batch-wait-us")) config.batch_wait_us = batch_wait_us;
  if (app.count("--max-queued")) config.max_queued_items = max_queued;
  if (app.count("--max-inflight")) config.max_inflight_calls = max_inflight;
  if (app.count("--port-file")) config.port_file = port_file;
  if (app.count("--log-level")) {
    auto level = automoma::server::ParseLogLevel(log_level);
    if (!level.ok()) {
      std::fprintf(stderr, "automoma-server: %s\n", std::string(level.status().message()).c_str());
      return 2;
    }
    config.log_level = *level;
  }
  if (auto status = automoma::server::ValidateServerConfig(config); !status.ok()) {
    std::fprintf(stderr, "automoma-server: config error: %s\n",
                 std::string(status.message()).c_str());
    return 2;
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
       {"version", std::string(automoma::kVersion)},
       {"threads", absl::StrCat((*server)->worker_threads())}});

  int signal_number = 0;
  sigwait(&stop_signals, &signal_number);
  Log(LogLevel::kInfo, "signal", {{"signal", signal_number == SIGINT ? "SIGINT" : "SIGTERM"}});
  (*server)->Drain(config.drain_grace_s);
  server->reset();
  return 0;
}
