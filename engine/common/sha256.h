#pragma once
// SHA-256 (FIPS 180-4) for dataset manifests: the checksums a user can
// verify with `sha256sum`. Streaming; O(n).

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "absl/status/statusor.h"

namespace automoma {

class Sha256 {
 public:
  Sha256();
  void Update(const void* data, size_t size);
  void Update(std::string_view text) { Update(text.data(), text.size()); }
  /// Lower-case hex digest; the object must not be updated afterwards.
  std::string HexDigest();

 private:
  void Compress(const uint8_t* block);
  std::array<uint32_t, 8> state_;
  std::array<uint8_t, 64> buffer_{};
  size_t buffered_ = 0;
  uint64_t length_bits_ = 0;
};

std::string Sha256Hex(std::string_view data);
/// SHA-256 of a file's bytes. NotFound if it cannot be read.
absl::StatusOr<std::string> Sha256File(const std::string& path);

}  // namespace automoma
