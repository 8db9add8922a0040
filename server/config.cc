#include "server/config.h"

#include <yaml-cpp/yaml.h>

#include <arpa/inet.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "engine/common/file_access.h"
#include "engine/common/status_macros.h"
#include "engine/common/yaml_reader.h"
#include "server/auth_policy.h"

namespace automoma::server {
namespace {

absl::Status CheckHostPort(const std::string& what, const std::string& address) {
  const auto colon = address.rfind(':');
  if (colon == std::string::npos || colon == 0) {
    return absl::InvalidArgumentError(
        absl::StrCat(what, " '", address, "' is not host:port (e.g. 127.0.0.1:50051)"));
  }
  int port = -1;
  if (!absl::SimpleAtoi(address.substr(colon + 1), &port) || port < 0 || port > 65535) {
    return absl::InvalidArgumentError(
        absl::StrCat(what, " '", address, "' has no valid port (0..65535)"));
  }
  return absl::OkStatus();
}

// A range bound or value as written in messages: integers without exponent.
std::string FormatNumber(double x) {
  if (std::isfinite(x) && std::floor(x) == x && std::fabs(x) < 1e15) {
    return absl::StrCat(static_cast<int64_t>(x));
  }
  return absl::StrFormat("%g", x);
}

// The problem with `text` as a number of `range`, or "" when it is fine
// (then *out holds it).
std::string RangeProblem(const std::string& text, NumericRange range, double* out) {
  double v = 0;
  if (!absl::SimpleAtod(text, &v)) {
    return absl::StrCat(range.integer ? "expected an integer" : "expected a number", ", got '",
                        text, "'");
  }
  if (!std::isfinite(v)) return absl::StrCat("expected a finite number, got '", text, "'");
  if (v < range.min || v > range.max) {
    return absl::StrCat(std::string(absl::StripAsciiWhitespace(text)), " is out of range ",
                        FormatRange(range));
  }
  if (range.integer && std::floor(v) != v) {
    return absl::StrCat("expected an integer, got '", text, "'");
  }
  *out = v;
  return "";
}

// A numeric key checked against its range (the error at the value's line).
absl::StatusOr<double> NumberKey(const YamlReader& yaml, const YAML::Node& value,
                                 const std::string& key, NumericRange range) {
  if (!value.IsScalar()) {
    return yaml.Error(value, key, range.integer ? "expected an integer" : "expected a number");
  }
  double v = 0;
  const std::string problem = RangeProblem(value.Scalar(), range, &v);
  if (!problem.empty()) return yaml.Error(value, key, problem);
  return v;
}

absl::StatusOr<int> IntKey(const YamlReader& yaml, const YAML::Node& value, const std::string& key,
                           NumericRange range) {
  AUTOMOMA_ASSIGN_OR_RETURN(const double v, NumberKey(yaml, value, key, range));
  return static_cast<int>(v);  // integral and inside an int range: exact
}

// A file path value: relative paths are relative to the config file's folder.
absl::StatusOr<std::string> PathKey(const YamlReader& yaml, const YAML::Node& value,
                                    const std::string& key, const std::filesystem::path& base) {
  AUTOMOMA_ASSIGN_OR_RETURN(const std::string text, yaml.String(value, key));
  if (text.empty()) return text;
  const std::filesystem::path p(text);
  return p.is_absolute() ? p.string() : (base / p).lexically_normal().string();
}

absl::Status ParseTls(const YamlReader& yaml, const YAML::Node& value,
                      const std::filesystem::path& base, TlsConfig& tls) {
  AUTOMOMA_RETURN_IF_ERROR(yaml.CheckKeys(
      value, "tls", {"cert_file", "key_file", "client_ca_file", "require_client_cert"}));
  for (const auto& item : value) {
    const std::string name = item.first.as<std::string>();
    const std::string key = YamlReader::Join("tls", name);
    if (name == "cert_file") {
      AUTOMOMA_ASSIGN_OR_RETURN(tls.cert_file, PathKey(yaml, item.second, key, base));
    } else if (name == "key_file") {
      AUTOMOMA_ASSIGN_OR_RETURN(tls.key_file, PathKey(yaml, item.second, key, base));
    } else if (name == "client_ca_file") {
      AUTOMOMA_ASSIGN_OR_RETURN(tls.client_ca_file, PathKey(yaml, item.second, key, base));
    } else if (name == "require_client_cert") {
      AUTOMOMA_ASSIGN_OR_RETURN(tls.require_client_cert, yaml.Bool(item.second, key));
    }
  }
  return absl::OkStatus();
}

absl::Status ParseAuth(const YamlReader& yaml, const YAML::Node& value,
                       const std::filesystem::path& base, AuthConfig& auth) {
  AUTOMOMA_RETURN_IF_ERROR(yaml.CheckKeys(value, "auth", {"tokens_file", "admin_tokens_file"}));
  for (const auto& item : value) {
    const std::string name = item.first.as<std::string>();
    const std::string key = YamlReader::Join("auth", name);
    if (name == "tokens_file") {
      AUTOMOMA_ASSIGN_OR_RETURN(auth.tokens_file, PathKey(yaml, item.second, key, base));
    } else if (name == "admin_tokens_file") {
      AUTOMOMA_ASSIGN_OR_RETURN(auth.admin_tokens_file, PathKey(yaml, item.second, key, base));
    }
  }
  return absl::OkStatus();
}

// One key of the config into `config` (the shared YAML reader's errors:
// "<file>:<line>: <key>: <problem>").
absl::Status ParseKey(const YamlReader& yaml, const std::string& key, const YAML::Node& value,
                      const std::filesystem::path& base, ServerConfig& config) {
  if (key == "listen_address") {
    AUTOMOMA_ASSIGN_OR_RETURN(config.listen_address, yaml.String(value, key));
  } else if (key == "metrics_address") {
    AUTOMOMA_ASSIGN_OR_RETURN(config.metrics_address, yaml.String(value, key));
  } else if (key == "worker_threads") {
    AUTOMOMA_ASSIGN_OR_RETURN(config.worker_threads,
                              IntKey(yaml, value, key, config_ranges::kWorkerThreads));
  } else if (key == "asset_roots") {
    AUTOMOMA_RETURN_IF_ERROR(yaml.CheckSequence(value, key));
    config.asset_roots.clear();
    for (const YAML::Node& root : value) {
      AUTOMOMA_ASSIGN_OR_RETURN(const std::string r, yaml.NonEmptyString(root, key));
      // Relative roots are relative to the config file's folder.
      const std::filesystem::path p(r);
      config.asset_roots.push_back(p.is_absolute() ? p.string()
                                                   : (base / p).lexically_normal().string());
    }
  } else if (key == "cache_budget_mb") {
    AUTOMOMA_ASSIGN_OR_RETURN(const double mb,
                              NumberKey(yaml, value, key, config_ranges::kCacheBudgetMb));
    config.cache_budget_bytes = static_cast<uint64_t>(mb * 1024.0 * 1024.0);  // <= 2^40
  } else if (key == "max_message_mb") {
    AUTOMOMA_ASSIGN_OR_RETURN(const double mb,
                              NumberKey(yaml, value, key, config_ranges::kMaxMessageMb));
    config.max_message_bytes = static_cast<int>(mb * 1024.0 * 1024.0);  // < 2^31
  } else if (key == "max_batch_size") {
    AUTOMOMA_ASSIGN_OR_RETURN(config.max_batch_size,
                              IntKey(yaml, value, key, config_ranges::kMaxBatchSize));
  } else if (key == "batching") {
    AUTOMOMA_ASSIGN_OR_RETURN(config.batching, yaml.Bool(value, key));
  } else if (key == "solver_batch_size") {
    AUTOMOMA_ASSIGN_OR_RETURN(config.solver_batch_size,
                              IntKey(yaml, value, key, config_ranges::kSolverBatchSize));
  } else if (key == "batch_wait_us") {
    AUTOMOMA_ASSIGN_OR_RETURN(config.batch_wait_us,
                              IntKey(yaml, value, key, config_ranges::kBatchWaitUs));
  } else if (key == "max_queued_items") {
    AUTOMOMA_ASSIGN_OR_RETURN(config.max_queued_items,
                              IntKey(yaml, value, key, config_ranges::kMaxQueuedItems));
  } else if (key == "max_concurrent_jobs") {
    AUTOMOMA_ASSIGN_OR_RETURN(config.max_concurrent_jobs,
                              IntKey(yaml, value, key, config_ranges::kMaxConcurrentJobs));
  } else if (key == "max_inflight_calls") {
    AUTOMOMA_ASSIGN_OR_RETURN(config.max_inflight_calls,
                              IntKey(yaml, value, key, config_ranges::kMaxInflightCalls));
  } else if (key == "drain_grace_s") {
    AUTOMOMA_ASSIGN_OR_RETURN(config.drain_grace_s,
                              NumberKey(yaml, value, key, config_ranges::kDrainGraceS));
  } else if (key == "log_level") {
    AUTOMOMA_ASSIGN_OR_RETURN(const std::string level, yaml.String(value, key));
    auto parsed = ParseLogLevel(level);
    if (!parsed.ok()) return yaml.Error(value, key, std::string(parsed.status().message()));
    config.log_level = *parsed;
  } else if (key == "tls") {
    AUTOMOMA_RETURN_IF_ERROR(ParseTls(yaml, value, base, config.tls));
  } else if (key == "auth") {
    AUTOMOMA_RETURN_IF_ERROR(ParseAuth(yaml, value, base, config.auth));
  } else if (key == "allow_insecure_remote") {
    AUTOMOMA_ASSIGN_OR_RETURN(config.allow_insecure_remote, yaml.Bool(value, key));
  }
  return absl::OkStatus();
}

// A readable PEM file holding `marker` ("BEGIN CERTIFICATE"): caught here
// with the key's name instead of as gRPC's bare "cannot listen".
absl::Status CheckPemFile(const std::string& key, const std::string& path,
                          const std::string& marker) {
  AUTOMOMA_ASSIGN_OR_RETURN(const std::string text, ReadFile(path, key));
  if (!absl::StrContains(text, marker)) {
    return absl::InvalidArgumentError(
        absl::StrCat(key, " '", path, "' is not PEM: no '-----", marker, "' line"));
  }
  return absl::OkStatus();
}

absl::Status ValidateTlsAndAuth(const ServerConfig& config) {
  const TlsConfig& tls = config.tls;
  if (tls.cert_file.empty() != tls.key_file.empty()) {
    return absl::InvalidArgumentError(absl::StrCat(
        "tls.cert_file (--tls-cert) and tls.key_file (--tls-key) go together: ",
        tls.cert_file.empty() ? "key_file" : "cert_file", " is set, the other is not"));
  }
  if (!tls.client_ca_file.empty() && !tls.enabled()) {
    return absl::InvalidArgumentError(
        "tls.client_ca_file (--tls-client-ca, mTLS) needs tls.cert_file and tls.key_file: the "
        "server presents its own certificate before it checks the client's");
  }
  if (tls.enabled()) {
    AUTOMOMA_RETURN_IF_ERROR(CheckPemFile("tls.cert_file", tls.cert_file, "BEGIN CERTIFICATE"));
    AUTOMOMA_RETURN_IF_ERROR(CheckPemFile("tls.key_file", tls.key_file, "PRIVATE KEY"));
  }
  if (!tls.client_ca_file.empty()) {
    AUTOMOMA_RETURN_IF_ERROR(
        CheckPemFile("tls.client_ca_file", tls.client_ca_file, "BEGIN CERTIFICATE"));
  }
  if (!config.auth.tokens_file.empty()) {
    AUTOMOMA_RETURN_IF_ERROR(LoadTokenFile(config.auth.tokens_file, "auth.tokens_file").status());
  }
  if (!config.auth.admin_tokens_file.empty()) {
    AUTOMOMA_RETURN_IF_ERROR(
        LoadTokenFile(config.auth.admin_tokens_file, "auth.admin_tokens_file").status());
  }
  if (!tls.enabled() && !config.allow_insecure_remote &&
      !IsLoopbackAddress(config.listen_address)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "listen_address '", config.listen_address,
        "' is not a loopback address and TLS is off: requests (and bearer tokens) would cross "
        "the network in plaintext. Set tls.cert_file and tls.key_file (--tls-cert, --tls-key), "
        "or pass --allow-insecure-remote (allow_insecure_remote: true) when the network is "
        "trusted or TLS ends in front of the server"));
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<LogLevel> ParseLogLevel(const std::string& text) {
  if (text == "debug") return LogLevel::kDebug;
  if (text == "info") return LogLevel::kInfo;
  if (text == "warning" || text == "warn") return LogLevel::kWarning;
  if (text == "error") return LogLevel::kError;
  return absl::InvalidArgumentError(
      absl::StrCat("log level '", text, "' is not one of debug, info, warning, error"));
}

absl::StatusOr<ServerConfig> ParseServerConfig(const std::string& yaml_text,
                                               const std::string& origin) {
  AUTOMOMA_ASSIGN_OR_RETURN(const YAML::Node root, ParseYamlText(yaml_text, origin));
  ServerConfig config;
  if (root.IsNull()) return config;
  const YamlReader yaml(origin);
  AUTOMOMA_RETURN_IF_ERROR(yaml.CheckKeys(
      root, "",
      {"listen_address", "metrics_address", "worker_threads", "asset_roots", "cache_budget_mb",
       "max_message_mb", "max_batch_size", "drain_grace_s", "log_level", "batching",
       "solver_batch_size", "batch_wait_us", "max_queued_items", "max_concurrent_jobs",
       "max_inflight_calls", "tls", "auth", "allow_insecure_remote"}));
  const std::filesystem::path base = std::filesystem::path(origin).parent_path();
  for (const auto& item : root) {
    AUTOMOMA_RETURN_IF_ERROR(
        ParseKey(yaml, item.first.as<std::string>(), item.second, base, config));
  }
  return config;
}

absl::StatusOr<ServerConfig> LoadServerConfig(const std::string& path) {
  AUTOMOMA_ASSIGN_OR_RETURN(const std::string text, ReadFile(path, "config file"));
  return ParseServerConfig(text, path);
}

absl::Status ValidateServerConfig(const ServerConfig& config) {
  AUTOMOMA_RETURN_IF_ERROR(CheckHostPort("listen_address", config.listen_address));
  if (!config.metrics_address.empty()) {
    AUTOMOMA_RETURN_IF_ERROR(CheckHostPort("metrics_address", config.metrics_address));
  }
  AUTOMOMA_RETURN_IF_ERROR(
      CheckInRange("worker_threads", config.worker_threads, config_ranges::kWorkerThreads));
  AUTOMOMA_RETURN_IF_ERROR(CheckInRange("cache_budget_mb",
                                        static_cast<double>(config.cache_budget_bytes) / (1 << 20),
                                        config_ranges::kCacheBudgetMb));
  AUTOMOMA_RETURN_IF_ERROR(CheckInRange("max_message_mb",
                                        static_cast<double>(config.max_message_bytes) / (1 << 20),
                                        config_ranges::kMaxMessageMb));
  AUTOMOMA_RETURN_IF_ERROR(
      CheckInRange("max_batch_size", config.max_batch_size, config_ranges::kMaxBatchSize));
  AUTOMOMA_RETURN_IF_ERROR(
      CheckInRange("solver_batch_size", config.solver_batch_size, config_ranges::kSolverBatchSize));
  AUTOMOMA_RETURN_IF_ERROR(
      CheckInRange("batch_wait_us", config.batch_wait_us, config_ranges::kBatchWaitUs));
  AUTOMOMA_RETURN_IF_ERROR(
      CheckInRange("max_queued_items", config.max_queued_items, config_ranges::kMaxQueuedItems));
  AUTOMOMA_RETURN_IF_ERROR(
      CheckInRange("drain_grace_s", config.drain_grace_s, config_ranges::kDrainGraceS));
  AUTOMOMA_RETURN_IF_ERROR(CheckInRange("max_concurrent_jobs", config.max_concurrent_jobs,
                                        config_ranges::kMaxConcurrentJobs));
  AUTOMOMA_RETURN_IF_ERROR(CheckInRange("max_inflight_calls", config.max_inflight_calls,
                                        config_ranges::kMaxInflightCalls));
  for (const auto& root : config.asset_roots) {
    std::error_code ec;
    if (!std::filesystem::is_directory(root, ec)) {
      return absl::InvalidArgumentError(absl::StrCat("asset root '", root, "' is not a folder"));
    }
  }
  AUTOMOMA_RETURN_IF_ERROR(ValidateTlsAndAuth(config));
  return absl::OkStatus();
}

absl::StatusOr<double> ParseNumberInRange(const std::string& name, const std::string& text,
                                          NumericRange range) {
  double v = 0;
  const std::string problem = RangeProblem(text, range, &v);
  if (!problem.empty()) return absl::InvalidArgumentError(absl::StrCat(name, ": ", problem));
  return v;
}

std::string FormatRange(NumericRange range) {
  return absl::StrCat("[", FormatNumber(range.min), ", ", FormatNumber(range.max), "]");
}

absl::Status CheckInRange(const std::string& name, double value, NumericRange range) {
  if (!(value >= range.min && value <= range.max) ||
      (range.integer && std::floor(value) != value)) {
    return absl::InvalidArgumentError(
        absl::StrCat(name, ": ", FormatNumber(value), " is out of range ", FormatRange(range)));
  }
  return absl::OkStatus();
}

bool IsLoopbackAddress(const std::string& address) {
  if (absl::StartsWith(address, "unix:") || absl::StartsWith(address, "unix-abstract:")) {
    return true;
  }
  std::string host = address.substr(0, address.rfind(':'));
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') {
    host = host.substr(1, host.size() - 2);
  }
  if (absl::EqualsIgnoreCase(host, "localhost")) return true;
  in_addr v4{};
  if (inet_pton(AF_INET, host.c_str(), &v4) == 1) {
    return (ntohl(v4.s_addr) >> 24) == 127;  // 127.0.0.0/8
  }
  in6_addr v6{};
  if (inet_pton(AF_INET6, host.c_str(), &v6) == 1) {
    if (IN6_IS_ADDR_LOOPBACK(&v6)) return true;
    return IN6_IS_ADDR_V4MAPPED(&v6) && v6.s6_addr[12] == 127;  // ::ffff:127.x.y.z
  }
  return false;  // any other name may resolve to a public interface
}

}  // namespace automoma::server
