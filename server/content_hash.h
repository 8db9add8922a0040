#pragma once
// Content-derived ids: the same bytes and options always give the same id.
// 128 bits from two independent 64-bit FNV-1a streams (different offset
// bases), hex encoded, prefixed by the kind: "robot-3f2a…".

#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "absl/strings/str_format.h"

namespace automoma::server {

template <typename Parts>
std::string ContentIdOf(std::string_view kind, const Parts& parts) {
  uint64_t a = 0xcbf29ce484222325ull, b = 0x84222325cbf29ce4ull;
  constexpr uint64_t kPrime = 0x100000001b3ull;
  auto mix = [&](unsigned char c) {
    a = (a ^ c) * kPrime;
    b = (b ^ static_cast<unsigned char>(c + 0x5b)) * kPrime;
  };
  for (std::string_view part : parts) {
    for (unsigned char c : part) mix(c);
    // Separator with the length, so ("ab","c") and ("a","bc") differ.
    for (size_t n = part.size(), i = 0; i < 8; ++i, n >>= 8)
      mix(static_cast<unsigned char>(n & 0xff));
  }
  return absl::StrFormat("%s-%016x%016x", kind, a, b);
}

inline std::string ContentId(std::string_view kind, std::initializer_list<std::string_view> parts) {
  return ContentIdOf(kind, parts);
}
inline std::string ContentId(std::string_view kind, const std::vector<std::string>& parts) {
  return ContentIdOf(kind, parts);
}

}  // namespace automoma::server
