#include "ssf/datasets/sequence_stats.h"

#include <algorithm>
#include <cmath>

namespace ssf {
namespace {

template <typename Sample>
std::vector<TimestampNs> timesOf(const std::vector<Sample>& samples) {
  std::vector<TimestampNs> times;
  times.reserve(samples.size());
  for (const Sample& s : samples) times.push_back(s.t_ns);
  return times;
}

/// Length of [a0, a1] ∩ [b0, b1] in ns (0 when disjoint).
TimestampNs overlap(TimestampNs a0, TimestampNs a1, TimestampNs b0, TimestampNs b1) {
  return std::max<TimestampNs>(0, std::min(a1, b1) - std::max(a0, b0));
}

Coverage computeCoverage(const StreamStats& stream, const std::vector<TimestampNs>& gt_times,
                         const StreamStats& gt_stats, const SequenceStatsOptions& options) {
  Coverage coverage;
  coverage.stream = stream.name;
  coverage.range_s = stream.duration_s;
  if (stream.count == 0 || gt_times.empty()) return coverage;
  const TimestampNs t0 = stream.first_ns;
  const TimestampNs t1 = stream.last_ns;
  coverage.uncovered_start_s = nsToSeconds(std::max<TimestampNs>(0, std::min(t1, gt_stats.first_ns) - t0));
  coverage.uncovered_end_s = nsToSeconds(std::max<TimestampNs>(0, t1 - std::max(t0, gt_stats.last_ns)));

  const double gap_threshold_s = options.gap_factor * gt_stats.median_period_s;
  TimestampNs covered_ns = 0;
  for (std::size_t i = 1; i < gt_times.size(); ++i) {
    const TimestampNs dt = gt_times[i] - gt_times[i - 1];
    if (dt <= 0 || nsToSeconds(dt) > gap_threshold_s) continue;
    covered_ns += overlap(t0, t1, gt_times[i - 1], gt_times[i]);
  }
  coverage.covered_s = nsToSeconds(covered_ns);
  if (t1 > t0) {
    coverage.fraction = coverage.covered_s / coverage.range_s;
  } else {
    coverage.fraction = (t0 >= gt_stats.first_ns && t0 <= gt_stats.last_ns) ? 1.0 : 0.0;
  }
  return coverage;
}

}  // namespace

StreamStats computeStreamStats(const std::string& name, const std::vector<TimestampNs>& times,
                               const SequenceStatsOptions& options) {
  StreamStats stats;
  stats.name = name;
  stats.count = times.size();
  if (times.empty()) return stats;
  stats.first_ns = times.front();
  stats.last_ns = times.back();
  stats.duration_s = nsToSeconds(stats.last_ns - stats.first_ns);
  if (times.size() < 2) return stats;

  std::vector<TimestampNs> intervals;
  intervals.reserve(times.size() - 1);
  for (std::size_t i = 1; i < times.size(); ++i) {
    const TimestampNs dt = times[i] - times[i - 1];
    if (dt <= 0) {
      ++stats.duplicate_count;
    } else {
      intervals.push_back(dt);
    }
  }
  if (intervals.empty()) return stats;
  std::vector<TimestampNs> sorted = intervals;
  const auto middle = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
  std::nth_element(sorted.begin(), middle, sorted.end());
  double median_ns = static_cast<double>(*middle);
  if (sorted.size() % 2 == 0) {
    median_ns = 0.5 * (median_ns + static_cast<double>(*std::max_element(sorted.begin(), middle)));
  }
  stats.median_period_s = median_ns * 1e-9;
  stats.median_rate_hz = 1.0 / stats.median_period_s;

  const double gap_threshold_ns = options.gap_factor * median_ns;
  for (const TimestampNs dt : intervals) {
    if (static_cast<double>(dt) <= gap_threshold_ns) continue;
    ++stats.gap_count;
    stats.largest_gap_s = std::max(stats.largest_gap_s, nsToSeconds(dt));
    const auto missing = std::llround(static_cast<double>(dt) / median_ns) - 1;
    stats.dropped_estimate += static_cast<std::size_t>(std::max<long long>(0, missing));
  }
  return stats;
}

SequenceStats computeSequenceStats(const Sequence& sequence, const SequenceStatsOptions& options) {
  SequenceStats stats;
  std::vector<std::vector<TimestampNs>> camera_times;
  for (const CameraStream& camera : sequence.cameras) {
    camera_times.push_back(timesOf(camera.frames));
    stats.cameras.push_back(computeStreamStats(camera.calibration.name, camera_times.back(), options));
  }
  stats.imu = computeStreamStats(sequence.imu_calibration.name, timesOf(sequence.imu), options);
  if (sequence.ground_truth.empty()) return stats;

  const std::vector<TimestampNs> gt_times = timesOf(sequence.ground_truth);
  stats.ground_truth = computeStreamStats("ground_truth", gt_times, options);
  stats.coverage.push_back(computeCoverage(stats.imu, gt_times, *stats.ground_truth, options));
  for (const StreamStats& camera : stats.cameras) {
    stats.coverage.push_back(computeCoverage(camera, gt_times, *stats.ground_truth, options));
  }
  return stats;
}

}  // namespace ssf
