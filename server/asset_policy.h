#pragma once
// Which server-side files a request may name: only those that resolve, after
// following every symlink and "..", inside one of the configured asset roots.
// It is the FileResolver (engine/common/file_access.h) that every engine
// loader asks before it opens a file for a request, so a config, URDF, mesh,
// SRDF, sphere YAML, scene or job file that names a path outside the roots
// is refused wherever it is named.

#include <filesystem>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "engine/common/file_access.h"

namespace automoma::server {

class AssetPolicy final : public FileResolver {
 public:
  /// Roots are canonicalised once; roots that do not exist are dropped.
  explicit AssetPolicy(const std::vector<std::string>& roots) : rooted_(roots) {}

  /// The canonical path of `path` if it lies inside a root. Errors:
  /// PERMISSION_DENIED (outside every root, including escapes by "../" or
  /// symlinks, or no roots configured), NOT_FOUND (inside but missing),
  /// INVALID_ARGUMENT (empty).
  absl::StatusOr<std::filesystem::path> Resolve(const std::filesystem::path& path,
                                                std::string_view what) const override;
  absl::StatusOr<std::filesystem::path> Resolve(const std::string& requested) const {
    return Resolve(std::filesystem::path(requested), "asset path");
  }

  const std::vector<std::filesystem::path>& roots() const { return rooted_.roots(); }

 private:
  RootedFileResolver rooted_;
};

}  // namespace automoma::server
