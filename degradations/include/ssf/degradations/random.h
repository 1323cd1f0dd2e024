#pragma once
// Counter-based random numbers for the degraders. Every random choice is a pure
// function of (seed, kind, frame index, ...): no sequential state is shared
// between frames, so the result does not depend on the order frames are
// processed in or on the thread count. The generator and the distributions are
// written out here (SplitMix64, Box-Muller) instead of std:: distributions,
// whose output differs between standard libraries.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>

#include <Eigen/Core>

namespace ssf {

inline constexpr double kRngPi = 3.14159265358979323846;

/// SplitMix64 finaliser (Steele, Lea, Flood 2014): a bijective 64-bit mix.
constexpr std::uint64_t splitMix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// Independent random stream for one key tuple, e.g. {seed, kind, frame, purpose}.
class CounterRng {
 public:
  CounterRng(std::initializer_list<std::uint64_t> keys) {
    std::uint64_t state = 0x6A09E667F3BCC908ull;
    for (const std::uint64_t key : keys) state = splitMix64(state ^ splitMix64(key));
    state_ = state;
  }

  std::uint64_t nextU64() {
    state_ += 0x9E3779B97F4A7C15ull;
    return splitMix64(state_);
  }
  /// Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(nextU64() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [0, n) (n > 0); modulo bias below 2^-40 for image-sized n.
  std::uint64_t below(std::uint64_t n) { return nextU64() % n; }
  /// Standard normal (Box-Muller, one value per call).
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kRngPi * u2);
  }
  /// Uniform direction on the unit sphere.
  Eigen::Vector3d unitVector() {
    const double z = uniform(-1.0, 1.0);
    const double phi = uniform(0.0, 2.0 * kRngPi);
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    return {r * std::cos(phi), r * std::sin(phi), z};
  }

 private:
  std::uint64_t state_ = 0;
};

}  // namespace ssf
