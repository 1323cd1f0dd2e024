// The window's counters and mean stage timings for EstimatorDiagnostics.
#include <algorithm>
#include <cmath>

#include "ssf/estimator/optimizer/sliding_window_estimator.h"

namespace ssf::optimizer {

EstimatorDiagnostics SlidingWindowEstimator::diagnostics() const {
  EstimatorDiagnostics d = diagnostics_;
  const double solves = std::max<double>(1.0, static_cast<double>(stats_.solves));
  d.counters["mean_solver_iterations"] = static_cast<double>(stats_.iterations) / solves;
  d.counters["mean_features_in_window"] = static_cast<double>(stats_.features) / solves;
  d.counters["learned_factors"] = static_cast<double>(stats_.learned_factors);
  d.counters["imu_gaps_bridged"] = static_cast<double>(stats_.imu_gaps);
  d.counters["imu_samples_dropped"] = static_cast<double>(stats_.imu_dropped);
  d.counters["outlier_tracks"] = static_cast<double>(stats_.outlier_tracks);
  d.counters["marginalizations"] = static_cast<double>(stats_.marginalizations);
  d.counters["marginalization_fallbacks"] = static_cast<double>(stats_.marginalization_fallbacks);
  d.counters["repropagations"] = static_cast<double>(stats_.repropagations);
  d.counters["frames_skipped"] = static_cast<double>(stats_.frames_skipped);
  if (options_.zero_velocity.enabled) d.counters["zero_velocity_frames"] = static_cast<double>(stats_.zero_velocity_frames);
  d.counters["gated_tracks"] = static_cast<double>(stats_.gated_tracks);
  d.counters["gated_frames"] = static_cast<double>(stats_.gated_frames);
  d.counters["gated_imu_windows"] = static_cast<double>(stats_.gated_imu);
  d.counters["gating_resolves"] = static_cast<double>(stats_.resolves);
  d.counters["failures"] = static_cast<double>(diagnostics_.failures.size());
  if (triesDynamic(options_.initialization)) d.counters["initialized_dynamically"] = initialized_dynamically_ ? 1.0 : 0.0;
  d.counters["learned_rotation_floored"] = static_cast<double>(stats_.rotation_floored);
  d.counters["learned_rejected"] = static_cast<double>(stats_.learned_rejected);
  if (stats_.biased_factors > 0) {
    d.counters["learned_translation_slow_share"] = stats_.bias_alpha_sum / static_cast<double>(stats_.biased_factors);
  }
  if (stats_.learned_factors > 0) {
    d.counters["learned_rotation_mean_inflation"] =
        std::exp(stats_.rotation_inflation_log / static_cast<double>(stats_.learned_factors));
  }
  d.counters["learned_gyro_measured_rotations"] = static_cast<double>(stats_.gyro_measured_rotations);
  d.counters["window_size"] = static_cast<double>(options_.window_size);
  if (stats_.frontend_calls > 0) d.timings_ms["frontend"] = stats_.frontend_ms / static_cast<double>(stats_.frontend_calls);
  if (stats_.learned_calls > 0) d.timings_ms["learned"] = stats_.learned_ms / static_cast<double>(stats_.learned_calls);
  if (stats_.solves > 0) d.timings_ms["solve"] = stats_.solve_ms / solves;
  if (stats_.marginalizations > 0) {
    d.timings_ms["marginalization"] = stats_.marginalization_ms / static_cast<double>(stats_.marginalizations);
  }
  return d;
}

}  // namespace ssf::optimizer
