#pragma once
// Counter-keyed random stream for trajopt seeds: a pure function of its key
// (random_seed, problem index, seed index), so the numbers do not depend on
// threads or work order. SplitMix64 seeding, xoshiro256**, Box–Muller; no
// std:: distributions (their output is implementation-defined).

#include <cmath>
#include <cstdint>
#include <numbers>

namespace automoma::trajopt::internal {

inline uint64_t SplitMix64(uint64_t& state) {
  state += 0x9E3779B97F4A7C15ull;
  uint64_t z = state;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

class Rng {
 public:
  Rng(uint64_t a, uint64_t b, uint64_t c) {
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
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }
  double Normal() {
    double u = Uniform();
    while (u <= 0.0) u = Uniform();
    const double v = Uniform();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * std::numbers::pi * v);
  }

 private:
  static uint64_t Rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t s_[4];
};

}  // namespace automoma::trajopt::internal
