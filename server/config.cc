#include "server/config.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "engine/common/file_access.h"
#include "engine/common/status_macros.h"
#include "engine/common/yaml_reader.h"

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

// One key of the config into `config` (the shared YAML reader's errors:
// "<file>:<line>: <key>: <problem>").
absl::Status ParseKey(const YamlReader& yaml, const std::string& key, const YAML::Node& value,
                      const std::filesystem::path& base, ServerConfig& config) {
  if (key == "listen_address") {
    AUTOMOMA_ASSIGN_OR_RETURN(config.listen_address, yaml.String(value, key));
  } else if (key == "metrics_address") {
    AUTOMOMA_ASSIGN_OR_RETURN(config.metrics_address, yaml.String(value, key));
  } else if (key == "worker_threads") {
    AUTOMOMA_ASSIGN_OR_RETURN(config.worker_threads, yaml.Int(value, key));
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
    AUTOMOMA_ASSIGN_OR_RETURN(const double mb, yaml.Positive(value, key));
    config.cache_budget_bytes = static_cast<uint64_t>(mb * 1024.0 * 1024.0);
  } else if (key == "max_message_mb") {
    AUTOMOMA_ASSIGN_OR_RETURN(const double mb, yaml.Positive(value, key));
    if (mb > 2047) return yaml.Error(value, key, "must be in (0, 2047]");
    config.max_message_bytes = static_cast<int>(mb * 1024.0 * 1024.0);
  } else if (key == "max_batch_size") {
    AUTOMOMA_ASSIGN_OR_RETURN(config.max_batch_size, yaml.Int(value, key));
  } else if (key == "batching") {
    AUTOMOMA_ASSIGN_OR_RETURN(config.batching, yaml.Bool(value, key));
  } else if (key == "solver_batch_size") {
    AUTOMOMA_ASSIGN_OR_RETURN(config.solver_batch_size, yaml.Int(value, key));
  } else if (key == "batch_wait_us") {
    AUTOMOMA_ASSIGN_OR_RETURN(config.batch_wait_us, yaml.Int(value, key));
  } else if (key == "max_queued_items") {
    AUTOMOMA_ASSIGN_OR_RETURN(config.max_queued_items, yaml.Int(value, key));
  } else if (key == "max_inflight_calls") {
    AUTOMOMA_ASSIGN_OR_RETURN(config.max_inflight_calls, yaml.Int(value, key));
  } else if (key == "drain_grace_s") {
    AUTOMOMA_ASSIGN_OR_RETURN(config.drain_grace_s, yaml.Double(value, key));
  } else if (key == "log_level") {
    AUTOMOMA_ASSIGN_OR_RETURN(const std::string level, yaml.String(value, key));
    auto parsed = ParseLogLevel(level);
    if (!parsed.ok()) return yaml.Error(value, key, std::string(parsed.status().message()));
    config.log_level = *parsed;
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
       "solver_batch_size", "batch_wait_us", "max_queued_items", "max_inflight_calls"}));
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
  if (config.worker_threads < 0 || config.worker_threads > 1024) {
    return absl::InvalidArgumentError(absl::StrCat("worker_threads ", config.worker_threads,
                                                   " must be in [0, 1024] (0 = all cores)"));
  }
  if (config.max_batch_size <= 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("max_batch_size ", config.max_batch_size, " must be > 0"));
  }
  if (config.solver_batch_size <= 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("solver_batch_size ", config.solver_batch_size, " must be > 0"));
  }
  if (config.batch_wait_us < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("batch_wait_us ", config.batch_wait_us, " must be >= 0"));
  }
  if (config.max_queued_items <= 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("max_queued_items ", config.max_queued_items, " must be > 0"));
  }
  if (config.max_message_bytes <= 0) {
    return absl::InvalidArgumentError("max_message_mb must be > 0");
  }
  if (config.max_inflight_calls < 0) {
    return absl::InvalidArgumentError(absl::StrCat("max_inflight_calls ", config.max_inflight_calls,
                                                   " must be >= 0 (0 = 4 × worker threads)"));
  }
  if (!(config.drain_grace_s >= 0)) {
    return absl::InvalidArgumentError("drain_grace_s must be >= 0");
  }
  for (const auto& root : config.asset_roots) {
    std::error_code ec;
    if (!std::filesystem::is_directory(root, ec)) {
      return absl::InvalidArgumentError(absl::StrCat("asset root '", root, "' is not a folder"));
    }
  }
  return absl::OkStatus();
}

}  // namespace automoma::server
