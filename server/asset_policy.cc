#include "server/asset_policy.h"

#include "absl/strings/str_cat.h"

namespace automoma::server {
namespace {

bool IsInside(const std::filesystem::path& path, const std::filesystem::path& root) {
  auto p = path.begin();
  for (auto r = root.begin(); r != root.end(); ++r, ++p) {
    if (p == path.end() || *p != *r) return false;
  }
  return true;
}

}  // namespace

AssetPolicy::AssetPolicy(const std::vector<std::string>& roots) {
  for (const auto& root : roots) {
    std::error_code ec;
    auto canonical = std::filesystem::canonical(root, ec);
    if (!ec) roots_.push_back(canonical);
  }
}

absl::StatusOr<std::filesystem::path> AssetPolicy::Resolve(const std::string& requested) const {
  if (requested.empty()) return absl::InvalidArgumentError("empty asset path");
  if (roots_.empty()) {
    return absl::PermissionDeniedError(
        absl::StrCat("asset path '", requested, "' refused: the server has no asset roots (--asset-root)"));
  }
  std::error_code ec;
  // weakly_canonical follows the symlinks of the existing prefix and folds
  // "..", so a symlink or "../" escape is judged by where it really points.
  const auto resolved = std::filesystem::weakly_canonical(std::filesystem::absolute(requested, ec), ec);
  if (ec) return absl::InvalidArgumentError(absl::StrCat("cannot resolve asset path '", requested, "': ", ec.message()));
  bool inside = false;
  for (const auto& root : roots_) inside = inside || IsInside(resolved, root);
  if (!inside) {
    return absl::PermissionDeniedError(absl::StrCat("asset path '", requested, "' resolves to '", resolved.string(),
                                                    "', outside the allowed asset roots"));
  }
  if (!std::filesystem::exists(resolved, ec)) {
    return absl::NotFoundError(absl::StrCat("asset file '", requested, "' does not exist"));
  }
  return resolved;
}

}  // namespace automoma::server
