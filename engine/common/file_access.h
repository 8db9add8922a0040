#pragma once
// Reading the files that configs name, through one policy.
//
// Every engine loader (URDF, robot and object configs, SRDF, scenes, sphere
// YAML, meshes, dataset jobs) asks a FileResolver for the path it is about to
// open and opens what the resolver returns. A null resolver means "allow
// every path" (the command-line tools); the server hands in a
// RootedFileResolver so a request can only reach files below its asset roots,
// however the path is spelled (absolute, "../", symlinks).

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"

namespace automoma {

/// Decides whether a file may be opened, and under which path.
class FileResolver {
 public:
  virtual ~FileResolver() = default;

  /// The path to open for `path`. `what` names the file's role in messages
  /// ("URDF", "robot config", "mesh", ...). Errors: PERMISSION_DENIED when the
  /// policy refuses the path, NOT_FOUND when it allows it but it is missing,
  /// INVALID_ARGUMENT for an empty path.
  virtual absl::StatusOr<std::filesystem::path> Resolve(const std::filesystem::path& path,
                                                        std::string_view what) const = 0;
};

/// Allows every path and returns it unchanged (no existence check, so a
/// loader's own "does not exist" message is kept).
class AllowAllFileResolver final : public FileResolver {
 public:
  absl::StatusOr<std::filesystem::path> Resolve(const std::filesystem::path& path,
                                                std::string_view what) const override;
};

/// The process-wide AllowAllFileResolver.
const FileResolver& DefaultFileResolver();

/// Allows only files whose canonical path (every symlink and ".." resolved)
/// lies inside one of the roots. Resolve returns that canonical path.
class RootedFileResolver final : public FileResolver {
 public:
  /// Roots are canonicalised once (a root that is itself a symlink counts as
  /// its target); roots that do not exist are dropped.
  explicit RootedFileResolver(std::vector<std::string> roots);

  /// Errors: INVALID_ARGUMENT (empty path, unresolvable), PERMISSION_DENIED
  /// naming `what` and the file (outside every root, including escapes by
  /// "../" or symlinks, or no roots at all), NOT_FOUND (inside but missing).
  absl::StatusOr<std::filesystem::path> Resolve(const std::filesystem::path& path,
                                                std::string_view what) const override;

  /// The canonical roots.
  const std::vector<std::filesystem::path>& roots() const { return roots_; }

 private:
  std::vector<std::filesystem::path> roots_;
};

/// `files->Resolve(path, what)`, or `path` unchanged when `files` is null.
absl::StatusOr<std::filesystem::path> ResolveFile(const FileResolver* files,
                                                  const std::filesystem::path& path,
                                                  std::string_view what);

/// The whole file, after resolving `path` through `files` (null: allow all).
/// Errors: the resolver's, and NOT_FOUND "cannot read <what> '<path>': <reason>"
/// when the file cannot be opened or read (missing, a directory, no permission).
absl::StatusOr<std::string> ReadFile(const std::filesystem::path& path, std::string_view what,
                                     const FileResolver* files = nullptr);

}  // namespace automoma
