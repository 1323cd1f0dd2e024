#include "ssf/estimator/optimizer/sliding_window_options.h"

namespace ssf::optimizer {

std::optional<config::FieldProblem> findOptionsProblem(const SlidingWindowOptions& o) {
  auto fail = [](const char* key, const char* problem) { return std::optional<config::FieldProblem>(config::FieldProblem{key, problem}); };
  if (o.window_size < 2) return fail("window_size", "must be >= 2");
  if (!(o.max_imu_gap_s > 0.0)) return fail("max_imu_gap_s", "must be > 0");
  if (!(o.imu_gap_information_scale > 0.0 && o.imu_gap_information_scale <= 1.0)) {
    return fail("imu_gap_information_scale", "must be in (0, 1]");
  }
  if (!(o.marginalization_eigenvalue_epsilon > 0.0 && o.marginalization_eigenvalue_epsilon < 1.0)) {
    return fail("marginalization_eigenvalue_epsilon", "must be in (0, 1)");
  }
  if (o.failure.learned_divergence_frames < 0) return fail("failure.learned_divergence_frames", "must be >= 0");
  if (o.failure.learned_divergence_rejections < 1) return fail("failure.learned_divergence_rejections", "must be >= 1");
  if (!(o.imu_gated_information_scale > 0.0 && o.imu_gated_information_scale <= 1.0)) {
    return fail("imu_gated_information_scale", "must be in (0, 1]");
  }
  if (!(o.imu_hole.angular_acceleration_density >= 0.0)) return fail("imu_hole.angular_acceleration_density", "must be >= 0");
  if (!(o.imu_hole.jerk_density >= 0.0)) return fail("imu_hole.jerk_density", "must be >= 0");
  if (!(o.imu_gate_ratio >= 0.0)) return fail("imu_gate_ratio", "must be >= 0");
  if (!(o.imu_gate_confidence >= 0.0 && o.imu_gate_confidence < 1.0)) return fail("imu_gate_confidence", "must be in [0, 1)");
  if (o.solver.max_iterations < 1) return fail("solver.max_iterations", "must be >= 1");
  if (!(o.solver.max_solver_time_s > 0.0)) return fail("solver.max_solver_time_s", "must be > 0");
  if (o.solver.num_threads < 1) return fail("solver.num_threads", "must be >= 1");
  const LearnedResidualOptions& l = o.learned;
  if (!(l.configured_translation_variance > 0.0)) return fail("learned.configured_translation_variance", "must be > 0");
  if (!(l.configured_rotation_variance > 0.0)) return fail("learned.configured_rotation_variance", "must be > 0");
  if (!(l.min_translation_variance > 0.0)) return fail("learned.min_translation_variance", "must be > 0");
  if (!(l.min_rotation_variance > 0.0)) return fail("learned.min_rotation_variance", "must be > 0");
  if (!(l.translation_correlation_frames >= 1.0)) return fail("learned.translation_correlation_frames", "must be >= 1");
  if (!(l.translation_bias_correlation_frames >= 0.0)) {
    return fail("learned.translation_bias_correlation_frames", "must be >= 0");
  }
  if (!(l.translation_bias_fraction > 0.0 && l.translation_bias_fraction < 1.0)) {
    return fail("learned.translation_bias_fraction", "must be in (0, 1)");
  }
  if (l.translation_bias_whiteness_frames < 0) return fail("learned.translation_bias_whiteness_frames", "must be >= 0");
  if (l.translation_bias_whiteness_min_samples < 1) {
    return fail("learned.translation_bias_whiteness_min_samples", "must be >= 1");
  }
  if (!(l.translation_bias_max_std_m >= 0.0)) return fail("learned.translation_bias_max_std_m", "must be >= 0");
  if (l.translation_bias_correlation_frames > 0.0 && l.translation_correlation_frames != 1.0) {
    return fail("learned.translation_correlation_frames",
                "must be 1 when learned.translation_bias_correlation_frames > 0 (the bias state models the correlation)");
  }
  if (!(l.image_missing_variance_scale >= 1.0)) return fail("learned.image_missing_variance_scale", "must be >= 1");
  if (!(l.imu_missing_variance_scale >= 1.0)) return fail("learned.imu_missing_variance_scale", "must be >= 1");
  if (!(l.gate_min_weight > 0.0 && l.gate_min_weight <= 1.0)) return fail("learned.gate_min_weight", "must be in (0, 1]");
  if (!(l.gate_exponent > 0.0)) return fail("learned.gate_exponent", "must be > 0");
  if (!(l.loss.scale > 0.0)) return fail("learned.loss_scale", "must be > 0");
  if (l.rotation_consistency_frames < 0) return fail("learned.rotation_consistency_frames", "must be >= 0");
  if (!(l.gyro_measured_rotation_variance >= 0.0)) return fail("learned.gyro_measured_rotation_variance", "must be >= 0");
  if (l.rotation_consistency_min_samples < 1) return fail("learned.rotation_consistency_min_samples", "must be >= 1");
  if (!(l.outlier_confidence >= 0.0 && l.outlier_confidence < 1.0)) return fail("learned.outlier_confidence", "must be in [0, 1)");
  if (!(l.outlier_velocity_std_mps > 0.0)) return fail("learned.outlier_velocity_std_mps", "must be > 0");
  if (l.outlier_max_consecutive < 0) return fail("learned.outlier_max_consecutive", "must be >= 0");
  const VisualResidualOptions& v = o.visual;
  if (!(v.pixel_noise_px > 0.0)) return fail("visual.pixel_noise_px", "must be > 0");
  if (!(v.focal_length_px > 0.0)) return fail("visual.focal_length_px", "must be > 0");
  if (v.min_track_length < 2) return fail("visual.min_track_length", "must be >= 2");
  if (v.max_features < 0) return fail("visual.max_features", "must be >= 0");
  if (!(v.outlier_threshold_px > 0.0)) return fail("visual.outlier_threshold_px", "must be > 0");
  if (!(v.loss.scale > 0.0)) return fail("visual.loss_scale", "must be > 0");
  if (!(v.chi2_confidence > 0.0 && v.chi2_confidence < 1.0)) return fail("visual.chi2_confidence", "must be in (0, 1)");
  if (!(v.frame_outlier_fraction > 0.0 && v.frame_outlier_fraction <= 1.0)) {
    return fail("visual.frame_outlier_fraction", "must be in (0, 1]");
  }
  if (v.frame_min_tracks < 1) return fail("visual.frame_min_tracks", "must be >= 1");
  if (!(v.triangulation.min_depth_m > 0.0 && v.triangulation.max_depth_m > v.triangulation.min_depth_m)) {
    return fail("visual.min_depth_m", "need 0 < min_depth_m < max_depth_m");
  }
  const InitialStdOptions& s = o.initial_std;
  for (double value : {s.attitude_rad, s.position_m, s.velocity_mps, s.gyro_bias_radps, s.accel_bias_mps2,
                       s.static_velocity_mps}) {
    if (!(value > 0.0)) return fail("initial_std", "every standard deviation must be > 0");
  }
  const FailureDetectionOptions& f = o.failure;
  for (double value : {f.max_speed_mps, f.max_gyro_bias_radps, f.max_accel_bias_mps2, f.max_acceleration_mps2, f.max_imu_accel_mps2,
                       f.max_imu_gyro_radps, f.max_position_jump_m, f.max_mean_chi2}) {
    if (!(value > 0.0)) return fail("failure", "every limit must be > 0");
  }
  if (!(f.reinit_std_inflation >= 1.0)) return fail("failure.reinit_std_inflation", "must be >= 1");
  if (f.max_starved_frames < 1) return fail("failure.max_starved_frames", "must be >= 1");
  if (f.starvation_min_observed < 0 || f.starvation_min_tracks < 0) return fail("failure.starvation_min_observed", "must be >= 0");
  if (!(o.static_init.window_s > 0.0)) return fail("static_init.window_s", "must be > 0");
  if (auto problem = findDynamicInitProblem(o.dynamic_init)) return problem;
  return findZeroVelocityProblem(o.zero_velocity);
}

std::optional<config::FieldProblem> findZeroVelocityProblem(const ZeroVelocityOptions& z) {
  auto fail = [](const std::string& key, const std::string& problem) {
    return std::optional<config::FieldProblem>(config::FieldProblem{"zero_velocity." + key, problem});
  };
  if (!(z.imu_noise_multiplier > 0.0)) return fail("imu_noise_multiplier", "must be > 0");
  if (!(z.chi2_confidence >= 0.5 && z.chi2_confidence < 1.0)) return fail("chi2_confidence", "must be in [0.5, 1)");
  if (!(z.chi2_multiplier >= 0.0)) return fail("chi2_multiplier", "must be >= 0");
  if (z.min_imu_samples < 1) return fail("min_imu_samples", "must be >= 1");
  if (!(z.max_disparity_px >= 0.0)) return fail("max_disparity_px", "must be >= 0");
  if (z.min_common_features < 1) return fail("min_common_features", "must be >= 1");
  if (!(z.max_speed_mps >= 0.0)) return fail("max_speed_mps", "must be >= 0");
  if (!(z.velocity_noise_multiplier > 0.0)) return fail("velocity_noise_multiplier", "must be > 0");
  return std::nullopt;
}

std::optional<config::FieldProblem> findDynamicInitProblem(const DynamicInitOptions& d) {
  auto fail = [](const std::string& key, const std::string& problem) {
    return std::optional<config::FieldProblem>(config::FieldProblem{"dynamic_init." + key, problem});
  };
  if (!(d.window_s > 0.0)) return fail("window_s", "must be > 0");
  if (d.min_frames < 3) return fail("min_frames", "must be >= 3");
  if (d.min_features < 1) return fail("min_features", "must be >= 1");
  if (d.min_observations < 2) return fail("min_observations", "must be >= 2");
  for (double v : {d.max_gravity_error, d.max_reprojection_rms_px, d.pixel_std_px, d.attitude_std_rad, d.velocity_std_mps}) {
    if (!(v > 0.0)) return fail("max_gravity_error", "every bound and std must be > 0");
  }
  if (!(d.min_parallax_deg >= 0.0)) return fail("min_parallax_deg", "must be >= 0");
  return std::nullopt;
}

std::string toString(SlidingWindowMode mode) {
  switch (mode) {
    case SlidingWindowMode::kHybrid: return "hybrid";
    case SlidingWindowMode::kClassical: return "classical";
    case SlidingWindowMode::kFull: return "full";
  }
  return "?";
}

std::string toString(RobustLossKind kind) {
  switch (kind) {
    case RobustLossKind::kNone: return "none";
    case RobustLossKind::kHuber: return "huber";
    case RobustLossKind::kCauchy: return "cauchy";
  }
  return "?";
}

std::string toString(LinearSolverKind kind) {
  switch (kind) {
    case LinearSolverKind::kDenseSchur: return "dense_schur";
    case LinearSolverKind::kSparseSchur: return "sparse_schur";
    case LinearSolverKind::kDenseQr: return "dense_qr";
    case LinearSolverKind::kSparseNormalCholesky: return "sparse_normal_cholesky";
  }
  return "?";
}

std::string toString(LearnedResidualOptions::Gate gate) {
  return gate == LearnedResidualOptions::Gate::kVisual ? "visual" : "none";
}

}  // namespace ssf::optimizer
