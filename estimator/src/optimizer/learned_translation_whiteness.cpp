#include "ssf/estimator/optimizer/learned_translation_whiteness.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace ssf::optimizer {
namespace {

// Median of χ²(1): turns a median of squares into a mean square robustly.
constexpr double kChi2OneMedian = 0.454936;

}  // namespace

LearnedTranslationWhiteness::LearnedTranslationWhiteness(int horizon, int min_samples) {
  if (horizon < 1 || min_samples < 1) {
    throw std::invalid_argument("translation whiteness: horizon and min_samples must be >= 1");
  }
  horizon_ = static_cast<std::size_t>(horizon);
  min_samples_ = static_cast<std::size_t>(std::min(min_samples, horizon));
}

void LearnedTranslationWhiteness::add(const Eigen::Vector3d& error_difference, const Eigen::Vector3d& variance_sum) {
  if (!error_difference.allFinite() || !variance_sum.allFinite() || !(variance_sum.array() > 0.0).all()) return;
  history_.push_back(error_difference.array().square() / variance_sum.array());
  while (history_.size() > horizon_) history_.pop_front();
}

std::optional<Eigen::Vector3d> LearnedTranslationWhiteness::whiteShare() const {
  if (history_.size() < min_samples_) return std::nullopt;
  Eigen::Vector3d share;
  std::vector<double> values(history_.size());
  for (int axis = 0; axis < 3; ++axis) {
    for (std::size_t k = 0; k < history_.size(); ++k) values[k] = history_[k][axis];
    const std::size_t n = values.size();
    std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(n / 2), values.end());
    double median = values[n / 2];
    if (n % 2 == 0) {
      median = 0.5 * (median + *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(n / 2)));
    }
    share[axis] = median / kChi2OneMedian;
  }
  return share;
}

std::optional<Eigen::Vector3d> LearnedTranslationWhiteness::whiteShareUpperBound() const {
  const std::optional<Eigen::Vector3d> share = whiteShare();
  if (!share) return std::nullopt;
  constexpr double kMedianRelativeStd = 2.33;   // × 1/sqrt(n), for χ²(1)
  return *share * (1.0 + 2.0 * kMedianRelativeStd / std::sqrt(static_cast<double>(history_.size())));
}

}  // namespace ssf::optimizer
