#pragma once
// Bearer-token authorization of RPCs, without gRPC types: the token files,
// the constant-time token check, and which RPCs are open or admin-only.
// auth_credentials.h runs AuthPolicy::Check once per call, before any
// handler, for every method of every service on the port.

#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "server/config.h"

namespace automoma::server {

/// The tokens of one file: one per line, surrounding whitespace trimmed,
/// blank lines and lines starting with '#' ignored. Stored as SHA-256
/// digests so every comparison runs over the same 64 bytes.
struct TokenFile {
  std::vector<std::string> digests;  // Sha256Hex of each token
  bool world_readable = false;       // mode has o+r: the caller warns
};

/// Shortest token accepted: 16 characters (e.g. `openssl rand -hex 16` gives 32).
inline constexpr size_t kMinTokenLength = 16;

/// Reads a token file; `what` names it in errors ("auth.tokens_file").
/// Errors: NOT_FOUND when unreadable; INVALID_ARGUMENT for a file without
/// tokens, a token with inner whitespace or one shorter than kMinTokenLength
/// (naming the line, never the token).
absl::StatusOr<TokenFile> LoadTokenFile(const std::string& path, const std::string& what);

/// Full method names ("/automoma.v1.Planner/LoadScene") that need an admin
/// token when admin tokens are configured: they change what the server holds
/// (Load*, Evict) or write files on it (GenerateDataset). BuildVkc is not
/// among them: it only derives an entry from admin-loaded robots and objects,
/// and every Plan needs one.
bool IsAdminMethod(std::string_view full_method);
/// Methods that need no token: grpc.health.v1.Health/* (probes) and server
/// reflection (the schema is public in proto/).
bool IsOpenMethod(std::string_view full_method);

class AuthPolicy {
 public:
  /// Loads config.auth's files (LoadTokenFile's errors). `warnings` gets one
  /// line per world-readable file.
  static absl::StatusOr<AuthPolicy> Load(const AuthConfig& config,
                                         std::vector<std::string>* warnings = nullptr);
  AuthPolicy(std::vector<std::string> user_digests, std::vector<std::string> admin_digests);

  /// The verdict on one call: OK; UNAUTHENTICATED without a header, with
  /// more than one, one not of the form "Bearer <token>", or an unknown
  /// token; PERMISSION_DENIED for a user token on an admin method (when
  /// admin tokens are configured). `authorization` holds the values of
  /// every "authorization" header of the call. Messages never echo a token.
  absl::Status Check(std::string_view full_method,
                     const std::vector<std::string_view>& authorization) const;

 private:
  enum class Role { kNone, kUser, kAdmin };
  Role Identify(std::string_view token) const;

  std::vector<std::string> user_digests_;
  std::vector<std::string> admin_digests_;
};

/// a == b in time that depends only on the lengths (no early exit).
bool ConstantTimeEquals(std::string_view a, std::string_view b);

}  // namespace automoma::server
