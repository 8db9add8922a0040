#include "engine/sdf/edt.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace automoma::sdf {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

TEST(SquaredDistanceTransform1DTest, MatchesBruteForceOnRandomFunctions) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + static_cast<int>(rng() % 40);
    std::vector<float> f(n), d(n);
    std::vector<int> v(n);
    std::vector<double> z(n + 1);
    const int mode = trial % 3;  // 0: sparse sites, 1: random values, 2: no site
    for (int i = 0; i < n; ++i) {
      if (mode == 2) {
        f[i] = kInf;
      } else if (mode == 0) {
        f[i] = (rng() % 5 == 0) ? 0.0f : kInf;
      } else {
        f[i] = (rng() % 4 == 0) ? kInf : static_cast<float>(rng() % 50);
      }
    }
    SquaredDistanceTransform1D(f.data(), n, d.data(), v.data(), z.data());
    for (int q = 0; q < n; ++q) {
      float best = kInf;
      for (int p = 0; p < n; ++p) {
        if (f[p] < kInf) best = std::min(best, static_cast<float>((q - p) * (q - p)) + f[p]);
      }
      ASSERT_EQ(d[q], best) << "trial " << trial << " q " << q;
    }
  }
}

std::vector<float> BruteForce(const std::vector<std::uint8_t>& mask, const Eigen::Vector3i& dims,
                              bool sites_are_set) {
  const int nx = dims.x(), ny = dims.y(), nz = dims.z();
  std::vector<float> out(mask.size(), kInf);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        float best = kInf;
        for (int c = 0; c < nz; ++c)
          for (int b = 0; b < ny; ++b)
            for (int a = 0; a < nx; ++a) {
              if ((mask[a + nx * (b + ny * c)] != 0) != sites_are_set) continue;
              best = std::min(best, static_cast<float>((a - i) * (a - i) + (b - j) * (b - j) +
                                                       (c - k) * (c - k)));
            }
        out[i + nx * (j + ny * k)] = best;
      }
  return out;
}

TEST(SquaredEdtTest, MatchesBruteForceOnRandomMasks) {
  std::mt19937 rng(9);
  for (int trial = 0; trial < 24; ++trial) {
    const Eigen::Vector3i dims(1 + rng() % 11, 1 + rng() % 9, 1 + rng() % 10);
    const int density = 1 + trial % 6;  // sites with probability ~ density/30
    std::vector<std::uint8_t> mask(dims.prod());
    for (auto& m : mask) m = (static_cast<int>(rng() % 30) < density) ? 1 : 0;
    for (const bool sites_are_set : {true, false}) {
      const std::vector<float> expected = BruteForce(mask, dims, sites_are_set);
      for (const int threads : {1, 3}) {
        std::vector<float> out(mask.size(), -1.0f);
        SquaredEdt(mask, dims, sites_are_set, out, threads);
        for (size_t i = 0; i < mask.size(); ++i) {
          ASSERT_EQ(out[i], expected[i]) << "trial " << trial << " voxel " << i << " dims "
                                         << dims.transpose() << " threads " << threads;
        }
      }
    }
  }
}

TEST(SquaredEdtTest, NoSitesGivesInfinity) {
  const Eigen::Vector3i dims(4, 3, 2);
  std::vector<std::uint8_t> mask(24, 0);
  std::vector<float> out(24, 0.0f);
  SquaredEdt(mask, dims, /*sites_are_set=*/true, out, 2);
  for (float v : out) EXPECT_EQ(v, kInf);
  SquaredEdt(mask, dims, /*sites_are_set=*/false, out, 2);
  for (float v : out) EXPECT_EQ(v, 0.0f);
}

TEST(SquaredEdtTest, SingleSiteInLargeGridIsExactEuclidean) {
  const Eigen::Vector3i dims(64, 48, 40);
  std::vector<std::uint8_t> mask(dims.prod(), 0);
  const Eigen::Vector3i s(10, 40, 3);
  mask[s.x() + 64 * (s.y() + 48 * s.z())] = 1;
  std::vector<float> out(mask.size());
  SquaredEdt(mask, dims, true, out, 4);
  for (int k = 0; k < 40; k += 3)
    for (int j = 0; j < 48; j += 5)
      for (int i = 0; i < 64; i += 7) {
        const float expected = static_cast<float>((Eigen::Vector3i(i, j, k) - s).squaredNorm());
        ASSERT_EQ(out[i + 64 * (j + 48 * k)], expected);
      }
}

// Issue #14: the transform polls its stop per line and says why it stopped.
TEST(SquaredEdtTest, AStopEndsTheTransformAndSaysWhy) {
  const Eigen::Vector3i dims(40, 30, 20);
  std::vector<std::uint8_t> mask(24000, 0);
  mask[1234] = 1;
  std::vector<float> out(24000, 0.0f);
  const std::atomic<bool> cancelled{true};
  EXPECT_EQ(SquaredEdt(mask, dims, true, out, 2, StopCondition{}.WithFlag(&cancelled)),
            StopReason::kCancelled);
  EXPECT_EQ(SquaredEdt(mask, dims, true, out, 2, StopCondition{}.WithBudget(-1.0)),
            StopReason::kTimedOut);
  // A stop that never fires changes nothing, bit for bit.
  std::vector<float> plain(24000, 0.0f);
  EXPECT_EQ(SquaredEdt(mask, dims, true, plain, 2), StopReason::kNone);
  const std::atomic<bool> never{false};
  EXPECT_EQ(SquaredEdt(mask, dims, true, out, 2, StopCondition{}.WithFlag(&never).WithBudget(600)),
            StopReason::kNone);
  EXPECT_EQ(out, plain);
}

}  // namespace
}  // namespace automoma::sdf
