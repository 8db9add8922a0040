#include "engine/common/random.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace automoma {
namespace {

TEST(SplitMix64, MatchesTheReferenceSequence) {
  // Reference values of SplitMix64 seeded with 0 (Vigna's splitmix64.c).
  uint64_t state = 0;
  EXPECT_EQ(SplitMix64Next(state), 0xE220A8397B1DCDAFull);
  EXPECT_EQ(SplitMix64Next(state), 0x6E789E6AA1B965F4ull);
  EXPECT_EQ(SplitMix64Next(state), 0x06C45D188009454Full);
}

TEST(SplitMix64, MixSeedIsTheStreamValueAtIndexPlusOne) {
  for (uint64_t seed : {0ull, 1ull, 12345ull, ~0ull}) {
    SplitMixStream stream(seed);
    for (uint64_t i = 0; i < 5; ++i) EXPECT_EQ(MixSeed(seed, i), stream.Next()) << seed << " " << i;
  }
}

TEST(Rng, IsAPureFunctionOfItsKey) {
  Rng a(7, 1, 2), b(7, 1, 2), c(7, 2, 1), d(8, 1, 2);
  std::set<uint64_t> firsts;
  for (int k = 0; k < 100; ++k) {
    const uint64_t x = a.Next();
    EXPECT_EQ(x, b.Next());
    if (k == 0) {
      firsts.insert(x);
      firsts.insert(c.Next());
      firsts.insert(d.Next());
    }
  }
  EXPECT_EQ(firsts.size(), 3u);  // swapped or changed keys give other streams
}

TEST(Rng, UniformAndNormalHaveTheirMoments) {
  Rng rng(42);
  const int N = 200000;
  double su = 0, su2 = 0, sn = 0, sn2 = 0, sn4 = 0;
  for (int k = 0; k < N; ++k) {
    const double u = rng.Uniform(-1.0, 3.0);
    ASSERT_GE(u, -1.0);
    ASSERT_LT(u, 3.0);
    su += u;
    su2 += u * u;
    const double z = rng.Normal();
    ASSERT_TRUE(std::isfinite(z));
    sn += z;
    sn2 += z * z;
    sn4 += z * z * z * z;
  }
  const double mu = su / N, var_u = su2 / N - mu * mu;
  EXPECT_NEAR(mu, 1.0, 0.02);
  EXPECT_NEAR(var_u, 16.0 / 12.0, 0.02);
  EXPECT_NEAR(sn / N, 0.0, 0.01);
  EXPECT_NEAR(sn2 / N, 1.0, 0.015);
  EXPECT_NEAR(sn4 / N, 3.0, 0.1);  // kurtosis of a Gaussian
}

TEST(UnitDouble, CoversTheHalfOpenInterval) {
  EXPECT_EQ(UnitDouble(0), 0.0);
  EXPECT_LT(UnitDouble(~0ull), 1.0);
  EXPECT_GT(UnitDouble(~0ull), 1.0 - 1e-15);
}

}  // namespace
}  // namespace automoma
