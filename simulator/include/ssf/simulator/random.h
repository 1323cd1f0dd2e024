#pragma once
// Seeded random numbers whose sequence is fixed by the C++ standard (std::mt19937_64)
// and by this file (uniform and normal draws are computed here, not by
// std::*_distribution, whose output differs between standard libraries). Same seed,
// same numbers, on every platform: simulated sequences are byte-identical.
#include <cmath>
#include <cstdint>
#include <random>

namespace ssf::simulator {

inline constexpr double kTwoPi = 6.283185307179586476925;

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}

  /// Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [lo, hi] (inclusive).
  int uniformInt(int lo, int hi) {
    return lo + static_cast<int>(uniform() * static_cast<double>(hi - lo + 1));
  }
  /// True with probability p.
  bool bernoulli(double p) { return uniform() < p; }
  /// Standard normal (Box-Muller; one value per call, the sine partner is kept).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1 = uniform();
    while (u1 <= 0.0) u1 = uniform();
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(kTwoPi * u2);
    has_spare_ = true;
    return r * std::cos(kTwoPi * u2);
  }
  /// Raw 64 bits (to seed sub-generators).
  std::uint64_t next() { return engine_(); }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

/// Stateless 64-bit mixer (SplitMix64 finalizer): a pure function of its input, used for
/// per-pixel and per-texture-cell randomness so results never depend on evaluation order.
constexpr std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

/// Hash of a seed and two integer cell coordinates -> uniform in [0, 1).
inline double hashToUnit(std::uint64_t seed, std::int64_t i, std::int64_t j) {
  const std::uint64_t h = mix64(seed + static_cast<std::uint64_t>(i) * 0x8CB92BA72F3D8DD7ULL +
                                static_cast<std::uint64_t>(j) * 0xD1B54A32D192ED03ULL);
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

}  // namespace ssf::simulator
