#include "server/asset_policy.h"

#include "absl/strings/str_cat.h"

namespace automoma::server {

absl::StatusOr<std::filesystem::path> AssetPolicy::Resolve(const std::filesystem::path& path,
                                                           std::string_view what) const {
  if (!path.empty() && rooted_.roots().empty()) {
    return absl::PermissionDeniedError(
        absl::StrCat(std::string(what), " '", path.string(),
                     "' refused: the server has no asset roots (--asset-root)"));
  }
  return rooted_.Resolve(path, what);
}

}  // namespace automoma::server
