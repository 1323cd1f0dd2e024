#include "ssf/evaluation/evaluate.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "ssf/evaluation/absolute_error.h"
#include "ssf/evaluation/relative_error.h"

namespace ssf::evaluation {
namespace {

void finish(Metric& metric, bool has_labels) {
  metric.translation_stats = computeStatistics(metric.translation);
  metric.rotation_stats = computeStatistics(metric.rotation);
  if (has_labels) {
    metric.translation_by_label = splitStatistics(metric.translation, metric.masks);
    metric.rotation_by_label = splitStatistics(metric.rotation, metric.masks);
  }
}

Metric pairMetric(std::string name, std::string description, const EvaluationResult& r, const IndexPairs& pairs,
                  const std::vector<DegradationMask>& frame_masks) {
  Metric metric;
  metric.name = std::move(name);
  metric.description = std::move(description);
  metric.translation_unit = "m";
  metric.rotation_unit = "deg";
  PoseErrorSeries series = relativeErrors(r.association.T_W_B_gt, r.T_W_B_est_aligned, pairs);
  metric.translation = std::move(series.translation_m);
  metric.rotation = std::move(series.rotation_deg);
  for (const auto& [i, j] : pairs) {
    metric.distance_m.push_back(r.distance_m[j]);
    if (!frame_masks.empty()) metric.masks.push_back(spanMask(frame_masks, i, j));
  }
  return metric;
}

std::string formatDelta(double delta_m) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%g", delta_m);
  return buffer;
}

}  // namespace

const Metric* EvaluationResult::find(const std::string& name) const {
  for (const auto& m : metrics) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

EvaluationResult evaluate(const Trajectory& ground_truth, const Trajectory& estimate, const EvaluationOptions& options,
                          const std::optional<std::vector<FrameLabel>>& labels,
                          const TrajectoryDescription& ground_truth_description,
                          const TrajectoryDescription& estimate_description) {
  EvaluationResult r;
  r.association = associate(ground_truth, estimate, options.association, ground_truth_description,
                            estimate_description);
  const Association& a = r.association;
  r.alignment_method = options.alignment;
  r.aligned_on = (options.align_first_n == 0 || options.align_first_n > a.size()) ? a.size() : options.align_first_n;
  r.alignment = align(a.T_W_B_gt, a.T_W_B_est, options.alignment, options.align_first_n);
  r.T_W_B_est_aligned.reserve(a.size());
  for (const auto& T : a.T_W_B_est) r.T_W_B_est_aligned.push_back(r.alignment.apply(T));
  r.distance_m = travelledDistances(a.T_W_B_gt);

  std::vector<DegradationMask> frame_masks;
  if (labels) {
    std::vector<FrameLabel> sorted = *labels;
    std::sort(sorted.begin(), sorted.end(), [](const FrameLabel& x, const FrameLabel& y) { return x.t_ns < y.t_ns; });
    frame_masks = masksAtTimes(sorted, a.t_ns, secondsToNs(options.label_tolerance_s));
    r.has_labels = true;
  }

  // ATE.
  {
    Metric ate;
    ate.name = "ate";
    ate.description = "absolute trajectory error after " + toString(options.alignment) + " alignment";
    ate.translation_unit = "m";
    ate.rotation_unit = "deg";
    PoseErrorSeries series = absoluteErrors(a.T_W_B_gt, r.T_W_B_est_aligned);
    ate.translation = std::move(series.translation_m);
    ate.rotation = std::move(series.rotation_deg);
    ate.distance_m = r.distance_m;
    ate.masks = frame_masks;
    r.metrics.push_back(std::move(ate));
  }
  // The paper's per-frame relative pose error (mean = MAE).
  r.metrics.push_back(pairMetric("frame_to_frame", "per-frame relative pose error (paper: mean = MAE)", r,
                                 consecutivePairs(a.size()), frame_masks));
  // RPE over path-length deltas.
  for (const double delta : options.rpe.deltas_m) {
    const std::vector<SE3>& path = options.rpe.pairs_from_reference ? a.T_W_B_gt : r.T_W_B_est_aligned;
    const IndexPairs pairs = pairsByPath(path, delta, options.rpe.all_pairs, options.rpe.relative_tolerance * delta);
    r.metrics.push_back(pairMetric("rpe_" + formatDelta(delta) + "m",
                                   "relative pose error over " + formatDelta(delta) + " m of path", r, pairs,
                                   frame_masks));
  }
  // KITTI odometry: one sample per segment, in % and deg/100 m; its mean is the devkit's number.
  r.kitti = kittiOdometryErrors(a.T_W_B_gt, r.T_W_B_est_aligned, options.kitti);
  {
    Metric kitti;
    kitti.name = "kitti";
    kitti.description = "KITTI odometry segment errors (mean = devkit t_rel, r_rel)";
    kitti.translation_unit = "%";
    kitti.rotation_unit = "deg/100m";
    for (const auto& s : r.kitti.segments) {
      kitti.translation.push_back(100.0 * s.translation_error);
      kitti.rotation.push_back(100.0 * 180.0 / M_PI * s.rotation_error_rad_per_m);
      kitti.distance_m.push_back(r.distance_m[s.last_frame]);
      if (!frame_masks.empty()) kitti.masks.push_back(spanMask(frame_masks, s.first_frame, s.last_frame));
    }
    r.metrics.push_back(std::move(kitti));
  }
  r.motion_bias = motionBias(a.T_W_B_gt, r.T_W_B_est_aligned);
  for (auto& metric : r.metrics) finish(metric, r.has_labels);
  return r;
}

}  // namespace ssf::evaluation
