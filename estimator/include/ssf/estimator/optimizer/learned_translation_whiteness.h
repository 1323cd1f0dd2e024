#pragma once
// How much of a network's translation error is white, measured online
// (LearnedResidualOptions::translation_bias_whiteness_frames documents why).
//
// Over one frame pair the IMU predicts the relative translation from the previous solved
// state; e_k = t_net,k − t_imu,k is the network's error plus the state's velocity error
// times Δt. The velocity error changes slowly, so the difference of consecutive pairs,
// Δe = e_k − e_{k−1}, is free of it: for a network error with white variance w² and a slow
// part of variance s² and lag-1 correlation φ, E[Δe²] = 2w² + 2s²(1 − φ). Whitened by the
// claimed variances of the two pairs, the median of Δe² / (σ²_k + σ²_{k−1}) (made a mean by
// the χ²(1) median) is the share of the claimed variance that is white: 1 for a white
// network whose σ is right, near 0 for one whose errors are nearly constant. The slow
// share α = 1 − white is what the translation-bias state takes.
#include <cstddef>
#include <deque>
#include <optional>

#include <Eigen/Core>

namespace ssf::optimizer {

class LearnedTranslationWhiteness {
 public:
  /// horizon H >= 1 pair differences kept; min_samples >= 1 before an estimate is given.
  LearnedTranslationWhiteness(int horizon, int min_samples);

  /// Δe [m] of two consecutive pairs and σ²_k + σ²_{k−1} [m²] per axis; non-finite or
  /// non-positive entries are ignored.
  void add(const Eigen::Vector3d& error_difference, const Eigen::Vector3d& variance_sum);

  /// Per-axis white share median(Δe² / Σσ²) / 0.455 (not clamped); nullopt before min_samples.
  std::optional<Eigen::Vector3d> whiteShare() const;

  /// whiteShare() at its upper 2σ bound: × (1 + 2 · 2.33 / sqrt(n)), 2.33 / sqrt(n) being the
  /// relative std of the sample median of n χ²(1) values (1 / (2 sqrt(n) f(m) m), f the
  /// density at the median m). Why: over 40 pairs the estimate scatters by ~35 %, and a
  /// white network read as 20 % slow loses its velocity information (a slow state of std
  /// σ_b hides a velocity error of σ_b / Δt); the bound keeps it white, while a network
  /// whose errors are nearly constant (white share ~0.1) stays mostly slow.
  std::optional<Eigen::Vector3d> whiteShareUpperBound() const;

  std::size_t samples() const { return history_.size(); }

 private:
  std::size_t horizon_;
  std::size_t min_samples_;
  std::deque<Eigen::Vector3d> history_;   ///< whitened squares
};

}  // namespace ssf::optimizer
