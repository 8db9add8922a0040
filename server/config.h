#pragma once
// Server configuration: configs/server.yaml, overridden by command-line flags.

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace automoma::server {

enum class LogLevel { kDebug, kInfo, kWarning, kError };

struct ServerConfig {
  std::string listen_address = "127.0.0.1:50051";  // host:port; port 0 = ephemeral
  std::string metrics_address = "127.0.0.1:9464";  // host:port of /metrics; "" = off
  int worker_threads = 0;                          // 0 = hardware concurrency
  std::vector<std::string> asset_roots;            // folders paths may resolve into
  uint64_t cache_budget_bytes = 2ull << 30;        // all caches together
  int max_message_bytes = 64 << 20;                // gRPC send/receive limit
  int max_batch_size = 4096;                       // items per request
  // Dynamic batching (dynamic_batcher.h): IK goals of concurrent calls on the
  // same model and options are solved in one engine call.
  bool batching = true;        // false: every call solved on its own
  int solver_batch_size = 64;  // goals per engine call
  // Oldest goal's wait before a partial batch runs. 0 (default): a free
  // worker takes whatever is queued at once, so batches form only while all
  // workers are busy — measured best on CPU (bench/RESULTS.md "service":
  // 2000 µs cost a lone client 10× its throughput, 0 µs gains 1.5× at 16
  // clients over no batching).
  int batch_wait_us = 0;
  int max_queued_items = 65536;  // across all queues; beyond: UNAVAILABLE + retry pushback
  // Unbatched calls (LoadScene, Validate, ForwardKinematics, ...) running at
  // once; beyond: UNAVAILABLE + retry pushback. 0 = 4 × worker threads.
  int max_inflight_calls = 0;
  double drain_grace_s = 10.0;  // SIGTERM: time to finish in-flight calls
  LogLevel log_level = LogLevel::kInfo;
  std::string port_file;  // if set, "<grpc_port> <metrics_port>\n" is written here once listening
};

/// Parses a YAML config. Unknown keys, wrong types and bad values are
/// InvalidArgument naming the key; an unreadable file is NotFound.
absl::StatusOr<ServerConfig> LoadServerConfig(const std::string& path);
absl::StatusOr<ServerConfig> ParseServerConfig(const std::string& yaml_text,
                                               const std::string& origin);

/// Checks cross-field invariants (addresses are host:port with a valid port,
/// positive limits, asset roots exist). Also used after flag overrides.
absl::Status ValidateServerConfig(const ServerConfig& config);

absl::StatusOr<LogLevel> ParseLogLevel(const std::string& text);

}  // namespace automoma::server
