#pragma once
// Software version and build description, reported by GetServerInfo and
// written into every dataset file.

#include <string>
#include <string_view>

namespace automoma {

inline constexpr std::string_view kVersion = "0.1.0";

/// Human-readable build flags, e.g. "Release;sanitizers=off".
std::string_view BuildFlags();

}  // namespace automoma
