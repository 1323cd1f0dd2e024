#include "ssf/evaluation/absolute_error.h"

#include <cmath>
#include <stdexcept>

namespace ssf::evaluation {

PoseErrorSeries absoluteErrors(const std::vector<SE3>& ground_truth, const std::vector<SE3>& estimate_aligned) {
  if (ground_truth.size() != estimate_aligned.size()) throw std::invalid_argument("absoluteErrors: unpaired poses");
  PoseErrorSeries series;
  series.translation_m.reserve(ground_truth.size());
  series.rotation_deg.reserve(ground_truth.size());
  for (std::size_t i = 0; i < ground_truth.size(); ++i) {
    series.translation_m.push_back((ground_truth[i].translation() - estimate_aligned[i].translation()).norm());
    const Eigen::Quaterniond dq = ground_truth[i].rotation().conjugate() * estimate_aligned[i].rotation();
    series.rotation_deg.push_back(so3::angle(dq) * 180.0 / M_PI);
  }
  return series;
}

std::vector<double> travelledDistances(const std::vector<SE3>& poses) {
  std::vector<double> distances(poses.size(), 0.0);
  for (std::size_t i = 1; i < poses.size(); ++i) {
    distances[i] = distances[i - 1] + (poses[i].translation() - poses[i - 1].translation()).norm();
  }
  return distances;
}

}  // namespace ssf::evaluation
