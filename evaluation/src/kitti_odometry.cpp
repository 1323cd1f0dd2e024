#include "ssf/evaluation/kitti_odometry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

namespace ssf::evaluation {
namespace {

std::vector<float> trajectoryDistances(const std::vector<SE3>& poses) {
  std::vector<float> dist(poses.empty() ? 0 : 1, 0.0f);
  for (std::size_t i = 1; i < poses.size(); ++i) {
    // float throughout, step by step, as the devkit declares dx, dy, dz and dist.
    const Eigen::Vector3d d = poses[i - 1].translation() - poses[i].translation();
    const float dx = static_cast<float>(d.x());
    const float dy = static_cast<float>(d.y());
    const float dz = static_cast<float>(d.z());
    dist.push_back(dist[i - 1] + std::sqrt(dx * dx + dy * dy + dz * dz));
  }
  return dist;
}

std::optional<std::size_t> lastFrameFromSegmentLength(const std::vector<float>& dist, std::size_t first, float len) {
  for (std::size_t i = first; i < dist.size(); ++i) {
    if (dist[i] > dist[first] + len) return i;
  }
  return std::nullopt;
}

double rotationError(const Eigen::Matrix3d& R) {
  const double d = 0.5 * (R.trace() - 1.0);
  return std::acos(std::max(std::min(d, 1.0), -1.0));
}

}  // namespace

KittiResult kittiOdometryErrors(const std::vector<SE3>& ground_truth, const std::vector<SE3>& estimate,
                                const KittiOptions& options) {
  if (ground_truth.size() != estimate.size()) throw std::invalid_argument("kittiOdometryErrors: unpaired poses");
  if (options.step_frames == 0) throw std::invalid_argument("kittiOdometryErrors: step_frames must be >= 1");
  KittiResult result;
  const std::vector<float> dist = trajectoryDistances(ground_truth);
  for (std::size_t first = 0; first < ground_truth.size(); first += options.step_frames) {
    for (const double length : options.segment_lengths_m) {
      const float len = static_cast<float>(length);
      const std::optional<std::size_t> last = lastFrameFromSegmentLength(dist, first, len);
      if (!last) continue;
      const Eigen::Matrix4d delta_gt = ground_truth[first].matrix().inverse() * ground_truth[*last].matrix();
      const Eigen::Matrix4d delta_est = estimate[first].matrix().inverse() * estimate[*last].matrix();
      const Eigen::Matrix4d error = delta_est.inverse() * delta_gt;
      KittiSegment segment;
      segment.first_frame = first;
      segment.last_frame = *last;
      segment.length_m = static_cast<double>(len);
      segment.translation_error = error.block<3, 1>(0, 3).norm() / segment.length_m;
      segment.rotation_error_rad_per_m = rotationError(error.block<3, 3>(0, 0)) / segment.length_m;
      result.segments.push_back(segment);
    }
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  result.t_rel_percent = nan;
  result.r_rel_deg_per_100m = nan;
  if (!result.segments.empty()) {
    double t_sum = 0.0;
    double r_sum = 0.0;
    for (const auto& s : result.segments) {
      t_sum += s.translation_error;
      r_sum += s.rotation_error_rad_per_m;
    }
    const double n = static_cast<double>(result.segments.size());
    result.t_rel_percent = 100.0 * t_sum / n;
    result.r_rel_deg_per_100m = 100.0 * 180.0 / M_PI * r_sum / n;
  }
  for (const double length : options.segment_lengths_m) {
    KittiLengthSummary summary;
    summary.length_m = static_cast<double>(static_cast<float>(length));
    double t_sum = 0.0;
    double r_sum = 0.0;
    for (const auto& s : result.segments) {
      if (s.length_m != summary.length_m) continue;
      ++summary.segment_count;
      t_sum += s.translation_error;
      r_sum += s.rotation_error_rad_per_m;
    }
    if (summary.segment_count == 0) continue;
    const double n = static_cast<double>(summary.segment_count);
    summary.t_rel_percent = 100.0 * t_sum / n;
    summary.r_rel_deg_per_100m = 100.0 * 180.0 / M_PI * r_sum / n;
    result.per_length.push_back(summary);
  }
  return result;
}

}  // namespace ssf::evaluation
