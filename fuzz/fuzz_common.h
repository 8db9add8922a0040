#pragma once
// Shared pieces of the libFuzzer harnesses (fuzz/README.md).
//
// The config loaders open the files a config names through a FileResolver
// (engine/common/file_access.h). A harness must not reach arbitrary files
// (the input names them), yet a resolver that refuses everything would stop
// every object or scene config at its first `urdf:` / `config:` key and leave
// the rest of the reader unfuzzed. FixtureResolver therefore allows exactly a
// fixed list of committed, read-only files (the configs/ URDFs and object
// YAMLs, fuzz/fixtures/) and refuses every other path; nothing is written.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "engine/common/file_access.h"

#ifndef AUTOMOMA_SOURCE_DIR
#error "AUTOMOMA_SOURCE_DIR must name the source tree (fuzz/CMakeLists.txt defines it)"
#endif

namespace automoma::fuzz {

/// The committed source tree (configs/ and fuzz/fixtures/ are read from it).
inline std::filesystem::path SourceDir() { return std::filesystem::path(AUTOMOMA_SOURCE_DIR); }

/// Allows only the files listed at construction (compared after
/// lexically_normal, so "a/../b" spellings of an allowed file pass);
/// PERMISSION_DENIED for every other path, INVALID_ARGUMENT for an empty one.
class FixtureResolver final : public FileResolver {
 public:
  explicit FixtureResolver(const std::vector<std::filesystem::path>& allowed) {
    for (const auto& p : allowed) allowed_.insert(p.lexically_normal());
  }

  absl::StatusOr<std::filesystem::path> Resolve(const std::filesystem::path& path,
                                                std::string_view what) const override {
    if (path.empty())
      return absl::InvalidArgumentError(absl::StrCat("empty ", std::string(what), " path"));
    const std::filesystem::path normal = path.lexically_normal();
    if (allowed_.count(normal) != 0) return normal;
    return absl::PermissionDeniedError(
        absl::StrCat("fuzz: ", std::string(what), " '", path.string(), "' is not a fixture"));
  }

 private:
  std::set<std::filesystem::path> allowed_;
};

/// Every committed file that a harness may open: the URDFs and YAMLs of
/// configs/objects and configs/robots whose meshes need no file (lifter7.urdf
/// names meshes, which stay refused), and fuzz/fixtures/*.
inline const FixtureResolver& Fixtures() {
  static const FixtureResolver* const resolver = [] {
    std::vector<std::filesystem::path> allowed;
    for (const char* dir : {"configs/objects", "configs/robots", "fuzz/fixtures"}) {
      std::error_code ec;
      for (const auto& entry : std::filesystem::directory_iterator(SourceDir() / dir, ec)) {
        if (entry.is_regular_file()) allowed.push_back(entry.path());
      }
    }
    return new FixtureResolver(allowed);
  }();
  return *resolver;
}

/// The input as text (the loaders take std::string).
inline std::string AsText(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

}  // namespace automoma::fuzz
