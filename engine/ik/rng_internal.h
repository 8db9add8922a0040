#pragma once
// Counter-keyed random streams for the IK solver: a stream is a pure
// function of its key (e.g. (random_seed, goal index, seed index)), so the
// numbers a seed sees do not depend on threads or on the order of work.
// xoshiro256** (Blackman & Vigna) seeded through SplitMix64; uniform doubles
// from the top 53 bits; normals by Box–Muller. Identical on every platform
// (no std:: distributions, whose output is implementation-defined).

#include <cmath>
#include <cstdint>
#include <numbers>

namespace automoma::ik_internal {

inline uint64_t SplitMix64(uint64_t& state) {
  state += 0x9E3779B97F4A7C15ull;
  uint64_t z = state;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

class Rng {
 public:
  /// A stream keyed by up to three integers.
  explicit Rng(uint64_t a, uint64_t b = 0, uint64_t c = 0) {
    uint64_t h = a;
    uint64_t k = SplitMix64(h) ^ b;
    k = SplitMix64(k) ^ c;
    for (uint64_t& s : s_) s = SplitMix64(k);
  }

  uint64_t Next() {
    const uint64_t result = Rotl(s_[1] * 5, 7) * 9;
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = Rotl(s_[3], 45);
    return result;
  }

  /// Uniform in [0, 1).
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  /// Standard normal.
  double Normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u = Uniform();
    while (u <= 0.0) u = Uniform();
    const double v = Uniform();
    const double r = std::sqrt(-2.0 * std::log(u));
    spare_ = r * std::sin(2.0 * std::numbers::pi * v);
    has_spare_ = true;
    return r * std::cos(2.0 * std::numbers::pi * v);
  }

 private:
  static uint64_t Rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t s_[4];
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace automoma::ik_internal
