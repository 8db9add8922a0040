#pragma once
// Server configuration: configs/server.yaml, overridden by command-line flags.

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace automoma::server {

enum class LogLevel { kDebug, kInfo, kWarning, kError };

/// TLS of the gRPC port (server.cc). Off unless cert_file and key_file are
/// set; with client_ca_file, clients present a certificate signed by it (mTLS).
struct TlsConfig {
  std::string cert_file;       // PEM certificate chain of the server
  std::string key_file;        // PEM private key of cert_file
  std::string client_ca_file;  // PEM CA bundle that signs client certificates ("" = no mTLS)
  // With client_ca_file: true = a call without a valid client certificate is
  // refused in the handshake; false = a certificate is verified only when sent.
  bool require_client_cert = true;

  bool enabled() const { return !cert_file.empty(); }
};

/// Bearer-token authentication (auth.h). Off unless a tokens file is set;
/// then every RPC but grpc.health.v1 and reflection needs
/// `authorization: Bearer <token>` with a token of either file. With
/// admin_tokens_file, the RPCs that change server state or write files
/// (LoadRobot, LoadObject, LoadScene, Evict, GenerateDataset) need an admin token.
struct AuthConfig {
  std::string tokens_file;        // one token per line; '#' comments and blank lines ignored
  std::string admin_tokens_file;  // same format; admin tokens also pass as user tokens

  bool enabled() const { return !tokens_file.empty() || !admin_tokens_file.empty(); }
};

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
  // GenerateDataset jobs running at once (each uses worker_threads threads
  // for as long as it runs); beyond: RESOURCE_EXHAUSTED. 1..64.
  int max_concurrent_jobs = 2;
  LogLevel log_level = LogLevel::kInfo;
  std::string port_file;  // if set, "<grpc_port> <metrics_port>\n" is written here once listening
  TlsConfig tls;
  AuthConfig auth;
  // Plaintext gRPC on a non-loopback address is refused unless this is set
  // (ValidateServerConfig): tokens and requests would cross the network in clear.
  bool allow_insecure_remote = false;
};

/// The documented range of a numeric setting; the config key and its flag
/// share it. Values are checked as parsed numbers before any conversion to
/// an integer type, so no out-of-range double is ever cast.
struct NumericRange {
  double min;
  double max;
  bool integer;  // fractions are refused
};

namespace config_ranges {
inline constexpr NumericRange kWorkerThreads{0, 1024, true};  // 0 = all cores
// 10 KiB .. 1 TiB. Far below one robot's entry (~40 KiB) is useless but not
// wrong: tests run a server whose budget holds one and a half robots.
inline constexpr NumericRange kCacheBudgetMb{0.01, 1 << 20, false};
inline constexpr NumericRange kMaxMessageMb{1, 2047, false};        // gRPC's int limit: < 2 GiB
inline constexpr NumericRange kMaxBatchSize{1, 1 << 20, true};      // items per request
inline constexpr NumericRange kSolverBatchSize{1, 1 << 16, true};   // items per engine call
inline constexpr NumericRange kBatchWaitUs{0, 1000000, true};       // at most 1 s
inline constexpr NumericRange kMaxQueuedItems{1, 1 << 24, true};    // across all queues
inline constexpr NumericRange kMaxInflightCalls{0, 1 << 16, true};  // 0 = 4 × worker threads
inline constexpr NumericRange kMaxConcurrentJobs{1, 64, true};      // GenerateDataset jobs
inline constexpr NumericRange kDrainGraceS{0, 3600, false};         // at most 1 h
}  // namespace config_ranges

/// "[min, max]" as the messages write it.
std::string FormatRange(NumericRange range);

/// Parses `text` as a finite number inside `range` (an integer when
/// range.integer). INVALID_ARGUMENT "<name>: <text> is out of range [min, max]",
/// "<name>: '<text>' is not a number" or "<name>: <text> is not an integer".
absl::StatusOr<double> ParseNumberInRange(const std::string& name, const std::string& text,
                                          NumericRange range);
/// OK when `value` lies in `range` (and is integral when range.integer);
/// else INVALID_ARGUMENT "<name>: <value> is out of range [min, max]".
absl::Status CheckInRange(const std::string& name, double value, NumericRange range);

/// Parses a YAML config. Unknown keys, wrong types and bad values are
/// InvalidArgument naming the key; an unreadable file is NotFound. Relative
/// paths (asset roots, TLS and token files) are relative to the file's folder.
absl::StatusOr<ServerConfig> LoadServerConfig(const std::string& path);
absl::StatusOr<ServerConfig> ParseServerConfig(const std::string& yaml_text,
                                               const std::string& origin);

/// Checks cross-field invariants (addresses are host:port with a valid port,
/// numbers in their config_ranges:: ranges, asset roots exist, TLS and token files
/// readable and paired, no plaintext on a non-loopback address unless
/// allow_insecure_remote). Also used after flag overrides.
absl::Status ValidateServerConfig(const ServerConfig& config);

/// True for 127.0.0.0/8, ::1 (also v4-mapped), "localhost" and unix: addresses;
/// `address` is host:port as in listen_address. "0.0.0.0" and "[::]" (every
/// interface) are not loopback.
bool IsLoopbackAddress(const std::string& address);

absl::StatusOr<LogLevel> ParseLogLevel(const std::string& text);

}  // namespace automoma::server
