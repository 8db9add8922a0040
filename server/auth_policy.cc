#include "server/auth_policy.h"

#include <sys/stat.h>

#include <algorithm>
#include <set>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "engine/common/file_access.h"
#include "engine/common/sha256.h"
#include "engine/common/status_macros.h"

namespace automoma::server {
namespace {

constexpr std::string_view kPlanner = "/automoma.v1.Planner/";

bool IsSpace(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}

// (absl's string functions take absl::string_view, a separate type here.)
std::string_view Trim(std::string_view s) {
  while (!s.empty() && IsSpace(s.front())) s.remove_prefix(1);
  while (!s.empty() && IsSpace(s.back())) s.remove_suffix(1);
  return s;
}

bool StartsWithIgnoreCase(std::string_view s, std::string_view prefix) {
  if (s.size() < prefix.size()) return false;
  for (size_t i = 0; i < prefix.size(); ++i) {
    if (absl::ascii_tolower(static_cast<unsigned char>(s[i])) !=
        absl::ascii_tolower(static_cast<unsigned char>(prefix[i]))) {
      return false;
    }
  }
  return true;
}

}  // namespace

bool ConstantTimeEquals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    diff |= static_cast<unsigned char>(a[i]) ^ static_cast<unsigned char>(b[i]);
  }
  return diff == 0;
}

absl::StatusOr<TokenFile> LoadTokenFile(const std::string& path, const std::string& what) {
  AUTOMOMA_ASSIGN_OR_RETURN(const std::string text, ReadFile(path, what));
  TokenFile file;
  int line_number = 0;
  std::string_view rest = text;
  while (!rest.empty()) {
    const size_t end = std::min(rest.find('\n'), rest.size());
    const std::string_view token = Trim(rest.substr(0, end));
    rest.remove_prefix(std::min(end + 1, rest.size()));
    ++line_number;
    if (token.empty() || token.front() == '#') continue;
    for (const char c : token) {
      if (IsSpace(c)) {
        return absl::InvalidArgumentError(absl::StrCat(what, " '", path, "' line ", line_number,
                                                       ": a token has no whitespace inside"));
      }
    }
    if (token.size() < kMinTokenLength) {
      return absl::InvalidArgumentError(
          absl::StrCat(what, " '", path, "' line ", line_number, ": token of ", token.size(),
                       " characters; at least ", kMinTokenLength, " are needed"));
    }
    file.digests.push_back(Sha256Hex(token));
  }
  if (file.digests.empty()) {
    // An empty file must not silently mean "no one may call" or, worse, be
    // mistaken for auth being on while a typo emptied it.
    return absl::InvalidArgumentError(
        absl::StrCat(what, " '", path, "' has no tokens (one per line; '#' starts a comment)"));
  }
  struct stat info {};
  file.world_readable = ::stat(path.c_str(), &info) == 0 && (info.st_mode & S_IROTH) != 0;
  return file;
}

bool IsAdminMethod(std::string_view full_method) {
  static const std::set<std::string, std::less<>> kAdmin = {"LoadRobot", "LoadObject", "LoadScene",
                                                            "Evict", "GenerateDataset"};
  if (!full_method.starts_with(kPlanner)) return false;
  return kAdmin.contains(full_method.substr(kPlanner.size()));
}

bool IsOpenMethod(std::string_view full_method) {
  return full_method.starts_with("/grpc.health.v1.Health/") ||
         full_method.starts_with("/grpc.reflection.v1alpha.ServerReflection/") ||
         full_method.starts_with("/grpc.reflection.v1.ServerReflection/");
}

absl::StatusOr<AuthPolicy> AuthPolicy::Load(const AuthConfig& config,
                                            std::vector<std::string>* warnings) {
  std::vector<std::string> user, admin;
  auto load = [&](const std::string& path, const char* what,
                  std::vector<std::string>& into) -> absl::Status {
    if (path.empty()) return absl::OkStatus();
    AUTOMOMA_ASSIGN_OR_RETURN(TokenFile file, LoadTokenFile(path, what));
    if (file.world_readable && warnings != nullptr) {
      warnings->push_back(
          absl::StrCat(what, " '", path, "' is readable by every local user (chmod o-r it)"));
    }
    into = std::move(file.digests);
    return absl::OkStatus();
  };
  AUTOMOMA_RETURN_IF_ERROR(load(config.tokens_file, "auth.tokens_file", user));
  AUTOMOMA_RETURN_IF_ERROR(load(config.admin_tokens_file, "auth.admin_tokens_file", admin));
  return AuthPolicy(std::move(user), std::move(admin));
}

AuthPolicy::AuthPolicy(std::vector<std::string> user_digests,
                       std::vector<std::string> admin_digests)
    : user_digests_(std::move(user_digests)), admin_digests_(std::move(admin_digests)) {}

AuthPolicy::Role AuthPolicy::Identify(std::string_view token) const {
  // Every stored digest is compared, found or not, so the time taken says
  // nothing about which token (or how much of one) matched.
  const std::string digest = Sha256Hex(token);
  bool user = false, admin = false;
  for (const std::string& d : user_digests_) user |= ConstantTimeEquals(digest, d);
  for (const std::string& d : admin_digests_) admin |= ConstantTimeEquals(digest, d);
  if (admin) return Role::kAdmin;
  return user ? Role::kUser : Role::kNone;
}

absl::Status AuthPolicy::Check(std::string_view full_method,
                               const std::vector<std::string_view>& authorization) const {
  if (IsOpenMethod(full_method)) return absl::OkStatus();
  if (authorization.empty()) {
    return absl::UnauthenticatedError(
        "this server needs a bearer token: send metadata 'authorization: Bearer <token>'");
  }
  if (authorization.size() > 1) {
    return absl::UnauthenticatedError("more than one 'authorization' header");
  }
  constexpr std::string_view kBearer = "Bearer ";
  const std::string_view value = authorization.front();
  if (value.size() <= kBearer.size() || !StartsWithIgnoreCase(value, kBearer)) {
    return absl::UnauthenticatedError("the 'authorization' header is not 'Bearer <token>'");
  }
  const Role role = Identify(Trim(value.substr(kBearer.size())));
  if (role == Role::kNone) return absl::UnauthenticatedError("unknown bearer token");
  if (role == Role::kUser && !admin_digests_.empty() && IsAdminMethod(full_method)) {
    return absl::PermissionDeniedError(
        absl::StrCat(std::string(full_method.substr(kPlanner.size())),
                     " needs an admin token (auth.admin_tokens_file); this token is a user's"));
  }
  return absl::OkStatus();
}

}  // namespace automoma::server
