#include "engine/common/version.h"

namespace automoma {

std::string_view BuildFlags() {
#if defined(__SANITIZE_ADDRESS__)
  constexpr std::string_view kSanitizers = "asan+ubsan";
#else
  constexpr std::string_view kSanitizers = "none";
#endif
#if defined(NDEBUG)
  static const std::string flags = std::string("optimized;sanitizers=") + std::string(kSanitizers);
#else
  static const std::string flags = std::string("debug;sanitizers=") + std::string(kSanitizers);
#endif
  return flags;
}

}  // namespace automoma
