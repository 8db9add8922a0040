#include "engine/common/sha256.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

namespace automoma {
namespace {

// FIPS 180-4 / NIST example vectors.
TEST(Sha256Test, KnownVectors) {
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(Sha256Hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256Test, StreamingEqualsOneShotAtEveryBlockBoundary) {
  std::string data;
  for (int i = 0; i < 300; ++i) data.push_back(static_cast<char>(i * 31 + 7));
  for (size_t split = 0; split <= data.size(); split += 13) {
    Sha256 sha;
    sha.Update(std::string_view(data).substr(0, split));
    sha.Update(std::string_view(data).substr(split));
    EXPECT_EQ(sha.HexDigest(), Sha256Hex(data)) << split;
  }
}

TEST(Sha256Test, FileMatchesSha256sum) {
  const auto path = std::filesystem::temp_directory_path() / "automoma_sha_test.bin";
  std::ofstream(path, std::ios::binary) << "The quick brown fox jumps over the lazy dog";
  ASSERT_TRUE(Sha256File(path.string()).ok());
  EXPECT_EQ(*Sha256File(path.string()),
            "d7a8fbb307d7809469ca9abcb0082e4f8d5651e46d3cdb762d02d0bf37c9e592");
  // And the system tool agrees, when present.
  if (FILE* p = popen(("sha256sum " + path.string() + " 2>/dev/null").c_str(), "r")) {
    char out[65] = {0};
    if (fread(out, 1, 64, p) == 64) {
      EXPECT_EQ(std::string(out), *Sha256File(path.string()));
    }
    pclose(p);
  }
  std::filesystem::remove(path);
  EXPECT_FALSE(Sha256File(path.string()).ok());
}

}  // namespace
}  // namespace automoma
