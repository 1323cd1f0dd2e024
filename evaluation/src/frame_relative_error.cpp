#include "ssf/evaluation/frame_relative_error.h"

#include <cmath>
#include <stdexcept>

#include "ssf/core/input_error.h"
#include "ssf/core/so3.h"

namespace ssf::evaluation {

double relativeTranslationError(const Eigen::Vector3d& t_gt, const Eigen::Vector3d& t_est) {
  return (t_est - t_gt).norm();
}

double relativeRotationErrorDeg(const Eigen::Quaterniond& q_gt, const Eigen::Quaterniond& q_est) {
  return so3::angle(q_est.conjugate() * q_gt) * 180.0 / M_PI;
}

std::vector<std::optional<SE3>> consecutiveRelativePoses(const std::vector<std::optional<SE3>>& poses) {
  std::vector<std::optional<SE3>> relative;
  for (std::size_t k = 1; k < poses.size(); ++k) {
    if (poses[k - 1] && poses[k]) {
      relative.emplace_back(poses[k - 1]->inverse() * *poses[k]);
    } else {
      relative.emplace_back(std::nullopt);
    }
  }
  return relative;
}

std::vector<std::optional<SE3>> posesAtTimes(const Trajectory& trajectory, const std::vector<TimestampNs>& times_ns,
                                             TimestampNs time_offset_ns, const AssociationOptions& options) {
  std::vector<std::optional<SE3>> poses(times_ns.size());
  // The times become the "estimate" of an association against `trajectory`, so poses are
  // found exactly as the evaluation pairs them (interpolation, gaps, tolerance).
  Trajectory probe;
  probe.reserve(times_ns.size());
  for (const TimestampNs t : times_ns) probe.push_back({t + time_offset_ns, SE3()});
  AssociationOptions lookup = options;
  lookup.estimate_time_offset_ns = 0;
  try {
    const Association a = associate(trajectory, probe, lookup);
    for (std::size_t i = 0; i < a.size(); ++i) poses[a.est_index[i]] = a.T_W_B_gt[i];
  } catch (const InputError&) {
    // Fewer than two times covered: no pair can be formed, every pose stays absent.
  }
  return poses;
}

std::vector<std::optional<SE3>> groundTruthRelativePoses(const Trajectory& ground_truth,
                                                         const std::vector<TimestampNs>& frame_times_ns,
                                                         const FrameErrorOptions& options) {
  return consecutiveRelativePoses(posesAtTimes(ground_truth, frame_times_ns, options.time_offset_ns, options.ground_truth));
}

FrameRelativeErrors scoreRelativeMotions(const std::vector<std::optional<SE3>>& ground_truth,
                                         const std::vector<RelativeMotionEstimate>& predicted, bool has_translation,
                                         bool has_rotation) {
  if (ground_truth.size() != predicted.size()) {
    throw std::invalid_argument("scoreRelativeMotions: " + std::to_string(predicted.size()) + " predictions for " +
                                std::to_string(ground_truth.size()) + " frame pairs");
  }
  FrameRelativeErrors out;
  FrameRelativeErrorSummary& s = out.summary;
  s.has_translation = has_translation;
  s.has_rotation = has_rotation;
  std::vector<double> translation, rotation;
  for (std::size_t k = 0; k < ground_truth.size(); ++k) {
    if (!ground_truth[k]) continue;
    const SE3& gt = *ground_truth[k];
    out.frame_index.push_back(k + 1);
    std::optional<double> e_t, e_r;
    if (has_translation) {
      if (predicted[k].t_prev_curr) {
        e_t = relativeTranslationError(gt.translation(), *predicted[k].t_prev_curr);
        translation.push_back(*e_t);
      } else {
        ++s.missing_translation;
      }
    }
    if (has_rotation) {
      if (predicted[k].q_prev_curr) {
        e_r = relativeRotationErrorDeg(gt.rotation(), *predicted[k].q_prev_curr);
        rotation.push_back(*e_r);
      } else {
        ++s.missing_rotation;
      }
    }
    out.translation_m.push_back(e_t);
    out.rotation_deg.push_back(e_r);
    ++s.pairs;
  }
  s.translation_m = computeStatistics(translation);
  s.rotation_deg = computeStatistics(rotation);
  return out;
}

FrameRelativeErrors frameRelativeErrors(const Trajectory& ground_truth, const Trajectory& estimate,
                                        const std::vector<TimestampNs>& frame_times_ns, const FrameErrorOptions& options) {
  AssociationOptions nearest;
  nearest.interpolate = false;  // an estimator records a pose at each frame time: take it, never blend two
  nearest.max_time_difference_s = options.estimate_tolerance_s;
  const std::vector<std::optional<SE3>> estimated = consecutiveRelativePoses(posesAtTimes(estimate, frame_times_ns, 0, nearest));
  std::vector<RelativeMotionEstimate> predicted(estimated.size());
  for (std::size_t k = 0; k < estimated.size(); ++k) {
    if (estimated[k]) predicted[k] = RelativeMotionEstimate::fromPose(*estimated[k]);
  }
  return scoreRelativeMotions(groundTruthRelativePoses(ground_truth, frame_times_ns, options), predicted);
}

}  // namespace ssf::evaluation
