#pragma once
// Counter-keyed random streams, the one source of randomness in the engine.
// A stream is a pure function of its key (a seed and up to two indices, e.g.
// (random_seed, goal index, seed index)), so the numbers a piece of work sees
// do not depend on threads, batching or the order of work, and are the same
// on every platform and standard library (no std:: distributions, whose
// output is implementation-defined).
//
//   SplitMix64 (Steele, Lea & Flood, OOPSLA 2014): the finalizer and the
//     counter stream z_k = Finalize(seed + k·φ64), for seeding and for the
//     light users (scene generation, mock planners, seed mixing);
//   xoshiro256** (Blackman & Vigna), seeded through SplitMix64: the solvers'
//     stream, with uniform doubles from the top 53 bits and normals by
//     Box–Muller (both values of a pair are used).

#include <cmath>
#include <cstdint>
#include <numbers>

namespace automoma {

/// φ64 = 2⁶⁴/φ, SplitMix64's increment.
inline constexpr uint64_t kGoldenGamma = 0x9E3779B97F4A7C15ull;

/// SplitMix64's output function: a bijective 64-bit mixer.
constexpr uint64_t SplitMix64Finalize(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// Advances a SplitMix64 counter stream and returns its next value.
constexpr uint64_t SplitMix64Next(uint64_t& state) {
  state += kGoldenGamma;
  return SplitMix64Finalize(state);
}

/// An independent 64-bit key for sub-stream `index` of `seed`:
/// Finalize(seed + (index + 1)·φ64), the (index+1)-th value of seed's stream.
constexpr uint64_t MixSeed(uint64_t seed, uint64_t index) {
  return SplitMix64Finalize(seed + kGoldenGamma * (index + 1));
}

/// Uniform in [0, 1) from the top 53 bits of a 64-bit value.
constexpr double UnitDouble(uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1.0p-53; }

/// The SplitMix64 counter stream of one seed: cheap, for small draws.
class SplitMixStream {
 public:
  explicit SplitMixStream(uint64_t seed) : state_(seed) {}
  uint64_t Next() { return SplitMix64Next(state_); }
  /// Uniform in [0, 1).
  double Uniform() { return UnitDouble(Next()); }
  /// Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }

 private:
  uint64_t state_;
};

/// xoshiro256** keyed by up to three integers.
class Rng {
 public:
  explicit Rng(uint64_t a, uint64_t b = 0, uint64_t c = 0) {
    uint64_t h = a;
    uint64_t k = SplitMix64Next(h) ^ b;
    k = SplitMix64Next(k) ^ c;
    for (uint64_t& s : s_) s = SplitMix64Next(k);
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
  double Uniform() { return UnitDouble(Next()); }
  /// Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  /// Standard normal (Box–Muller; the second value of a pair is kept for the next call).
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
  static constexpr uint64_t Rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t s_[4];
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace automoma
