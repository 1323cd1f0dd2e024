#include "ssf/estimator/optimizer/learned_rotation_consistency.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace ssf::optimizer {
namespace {

double median(std::vector<double> values) {
  const std::size_t n = values.size();
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(n / 2), values.end());
  const double upper = values[n / 2];
  if (n % 2 == 1) return upper;
  return 0.5 * (upper + *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(n / 2)));
}

// Median of χ²(1): turns a median of squares into a mean square robustly.
constexpr double kChi2OneMedian = 0.454936;

}  // namespace

LearnedRotationConsistency::LearnedRotationConsistency(int horizon, int min_samples) {
  if (horizon < 1 || min_samples < 1) throw std::invalid_argument("rotation consistency: horizon and min_samples must be >= 1");
  horizon_ = static_cast<std::size_t>(horizon);
  min_samples_ = static_cast<std::size_t>(std::min(min_samples, horizon));
}

void LearnedRotationConsistency::add(const Eigen::Vector3d& disagreement) {
  if (!disagreement.allFinite()) return;
  history_.push_back(disagreement);
  while (history_.size() > horizon_) history_.pop_front();
}

std::optional<Eigen::Vector3d> LearnedRotationConsistency::varianceFloor() const {
  if (history_.size() < min_samples_) return std::nullopt;
  const double n = static_cast<double>(history_.size());
  const double h = static_cast<double>(horizon_);
  Eigen::Vector3d floor;
  std::vector<double> values(history_.size()), squares(history_.size());
  for (int axis = 0; axis < 3; ++axis) {
    for (std::size_t k = 0; k < history_.size(); ++k) {
      values[k] = history_[k][axis];
      squares[k] = values[k] * values[k];
    }
    const double s2 = median(squares) / kChi2OneMedian;   // ≈ σ_white² + drift²
    const double m = median(values);                     // ≈ drift per pair
    // The sample median scatters with variance ≈ (π/2)·s²/n: only the excess is a drift.
    const double drift2 = std::max(0.0, m * m - s2 * M_PI / (2.0 * n));
    floor[axis] = s2 + (h - 1.0) * drift2;
  }
  return floor;
}

}  // namespace ssf::optimizer
