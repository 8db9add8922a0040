#pragma once
// Which server-side files a request may name: only those that resolve, after
// following every symlink and "..", inside one of the configured asset roots.

#include <filesystem>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace automoma::server {

class AssetPolicy {
 public:
  /// Roots are canonicalised once; roots that do not exist are dropped.
  explicit AssetPolicy(const std::vector<std::string>& roots);

  /// The canonical path of `requested` if it lies inside a root.
  /// Errors: PERMISSION_DENIED (outside every root, including escapes by
  /// "../" or symlinks, or no roots configured), NOT_FOUND (inside but missing).
  absl::StatusOr<std::filesystem::path> Resolve(const std::string& requested) const;

  const std::vector<std::filesystem::path>& roots() const { return roots_; }

 private:
  std::vector<std::filesystem::path> roots_;
};

}  // namespace automoma::server
