#pragma once
// Locations of test inputs. Third-party assets live in ../shared/assets next
// to the checkout (override with $AUTOMOMA_SHARED_ASSETS); tests that need
// them call SKIP_WITHOUT_SHARED_ASSETS() and skip with a message when absent.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace automoma::testing {

inline std::filesystem::path SharedAssetsDir() {
  if (const char* env = std::getenv("AUTOMOMA_SHARED_ASSETS"); env && *env) return env;
  return AUTOMOMA_SHARED_ASSETS_DIR;
}

inline bool HaveSharedAssets() { return std::filesystem::is_directory(SharedAssetsDir()); }

/// Path of a file below the shared asset folder.
inline std::string SharedAsset(const std::string& relative) {
  return (SharedAssetsDir() / relative).string();
}

/// The bytes of a file ("" when it cannot be read).
inline std::string FileText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// The project's own files (configs/, ...), always present.
inline std::string ProjectFile(const std::string& relative) {
  return (std::filesystem::path(AUTOMOMA_SOURCE_DIR) / relative).string();
}

}  // namespace automoma::testing

#define SKIP_WITHOUT_SHARED_ASSETS()                                                               \
  do {                                                                                             \
    if (!::automoma::testing::HaveSharedAssets())                                                  \
      GTEST_SKIP() << "shared test assets not found at " << ::automoma::testing::SharedAssetsDir() \
                   << " (set AUTOMOMA_SHARED_ASSETS)";                                             \
  } while (0)
