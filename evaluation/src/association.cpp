#include "ssf/evaluation/association.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "ssf/core/input_error.h"

namespace ssf::evaluation {
namespace {

std::string describeRange(const Trajectory& trajectory, const TrajectoryDescription& description) {
  char buffer[256];
  if (trajectory.empty()) {
    std::snprintf(buffer, sizeof(buffer), "no poses");
  } else {
    std::snprintf(buffer, sizeof(buffer), "[%.6f, %.6f] s (%zu poses)", nsToSeconds(trajectory.front().t_ns),
                  nsToSeconds(trajectory.back().t_ns), trajectory.size());
  }
  return "'" + description.name + "' covers " + buffer + ", stamps read as " + description.time_unit;
}

/// Ground truth at time t, or nothing when t is not covered.
std::optional<SE3> groundTruthAt(const Trajectory& gt, TimestampNs t, const AssociationOptions& options) {
  const auto tolerance_ns = secondsToNs(options.max_time_difference_s);
  const auto later = std::lower_bound(gt.begin(), gt.end(), t,
                                      [](const StampedPose& p, TimestampNs time) { return p.t_ns < time; });
  const bool has_later = later != gt.end();
  const bool has_earlier = later != gt.begin();
  if (has_later && later->t_ns == t) return later->T_W_B;

  // Nearest sample within the tolerance (always the rule outside the covered range).
  std::optional<SE3> nearest;
  TimestampNs best = tolerance_ns + 1;
  if (has_later && later->t_ns - t < best) {
    best = later->t_ns - t;
    nearest = later->T_W_B;
  }
  if (has_earlier && t - std::prev(later)->t_ns < best) {
    best = t - std::prev(later)->t_ns;
    nearest = std::prev(later)->T_W_B;
  }
  if (options.interpolate && has_later && has_earlier) {
    const StampedPose& a = *std::prev(later);
    const StampedPose& b = *later;
    if (nsToSeconds(b.t_ns - a.t_ns) <= options.max_interpolation_gap_s) {
      const double alpha = static_cast<double>(t - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
      return SE3::interpolateDecoupled(a.T_W_B, b.T_W_B, alpha);
    }
  }
  return nearest;
}

}  // namespace

Association associate(const Trajectory& ground_truth, const Trajectory& estimate, const AssociationOptions& options,
                      const TrajectoryDescription& ground_truth_description,
                      const TrajectoryDescription& estimate_description) {
  Association result;
  result.estimate_count = estimate.size();
  result.ground_truth_count = ground_truth.size();
  const TimestampNs offset_ns = options.estimate_time_offset_ns;
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    const TimestampNs t = estimate[i].t_ns + offset_ns;
    const std::optional<SE3> gt = groundTruthAt(ground_truth, t, options);
    if (!gt) continue;
    result.t_ns.push_back(t);
    result.T_W_B_gt.push_back(*gt);
    result.T_W_B_est.push_back(estimate[i].T_W_B);
    result.est_index.push_back(i);
  }
  if (result.size() < 2) {
    char tolerance[160];
    std::snprintf(tolerance, sizeof(tolerance),
                  "; tolerance %.4g s, interpolation %s (gaps up to %.4g s), estimate offset %.6g s", 
                  options.max_time_difference_s, options.interpolate ? "on" : "off", options.max_interpolation_gap_s,
                  nsToSeconds(options.estimate_time_offset_ns));
    throw InputError(estimate_description.name, 0, "timestamp",
                     (result.size() == 0 ? std::string("no estimate pose") : std::string("only one estimate pose")) +
                         " matches the ground truth in time: ground truth " +
                         describeRange(ground_truth, ground_truth_description) + "; estimate " +
                         describeRange(estimate, estimate_description) + tolerance +
                         " (a factor of 1e9 between the ranges means one file holds nanoseconds and the other seconds)");
  }
  return result;
}

}  // namespace ssf::evaluation
