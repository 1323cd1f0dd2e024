#include "ssf/evaluation/relative_error.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace ssf::evaluation {

IndexPairs consecutivePairs(std::size_t pose_count) {
  IndexPairs pairs;
  for (std::size_t k = 1; k < pose_count; ++k) pairs.emplace_back(k - 1, k);
  return pairs;
}

IndexPairs pairsByPath(const std::vector<SE3>& poses, double delta_m, bool all_pairs, double tolerance_m) {
  if (!(delta_m > 0.0)) throw std::invalid_argument("pairsByPath: delta must be > 0 m");
  IndexPairs pairs;
  if (poses.size() < 2) return pairs;
  if (all_pairs) {
    const std::vector<double> distances = travelledDistances(poses);
    for (std::size_t i = 0; i + 1 < distances.size(); ++i) {
      std::size_t best = i + 1;
      double best_residual = std::numeric_limits<double>::infinity();
      for (std::size_t j = i + 1; j < distances.size(); ++j) {
        const double residual = std::abs(distances[j] - distances[i] - delta_m);
        if (residual < best_residual) {  // strict: the first minimum wins, as numpy.argmin
          best_residual = residual;
          best = j;
        }
      }
      if (best_residual <= tolerance_m) pairs.emplace_back(i, best);
    }
    return pairs;
  }
  std::vector<std::size_t> ids;
  double path = 0.0;
  for (std::size_t i = 1; i < poses.size(); ++i) {
    path += (poses[i].translation() - poses[i - 1].translation()).norm();
    if (path >= delta_m) {
      ids.push_back(i);
      path = 0.0;
    }
  }
  for (std::size_t k = 1; k < ids.size(); ++k) pairs.emplace_back(ids[k - 1], ids[k]);
  return pairs;
}

PoseErrorSeries relativeErrors(const std::vector<SE3>& ground_truth, const std::vector<SE3>& estimate,
                               const IndexPairs& pairs) {
  if (ground_truth.size() != estimate.size()) throw std::invalid_argument("relativeErrors: unpaired poses");
  PoseErrorSeries series;
  series.translation_m.reserve(pairs.size());
  series.rotation_deg.reserve(pairs.size());
  for (const auto& [i, j] : pairs) {
    const SE3 delta_gt = ground_truth[i].inverse() * ground_truth[j];
    const SE3 delta_est = estimate[i].inverse() * estimate[j];
    const SE3 error = delta_gt.inverse() * delta_est;
    series.translation_m.push_back(error.translation().norm());
    series.rotation_deg.push_back(so3::angle(error.rotation()) * 180.0 / M_PI);
  }
  return series;
}

}  // namespace ssf::evaluation
