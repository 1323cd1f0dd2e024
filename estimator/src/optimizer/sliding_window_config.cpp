// The one place the sliding-window YAML is parsed and printed.
#include "ssf/estimator/optimizer/sliding_window_config.h"

#include <limits>
#include <vector>

#include "ssf/core/config_reader.h"
#include "ssf/core/input_error.h"
#include "ssf/estimator/initialization_config.h"

namespace ssf::optimizer {
namespace {

constexpr int kAnyInt = std::numeric_limits<int>::max();
constexpr double kAnyReal = std::numeric_limits<double>::max();

config::Schema schema(SlidingWindowOptions& o) {
  config::Schema s("sliding_window");
  // The ranges live in findOptionsProblem (the estimator checks options built in code
  // the same way); the schema adds the types, the words and the units.
  auto i = [&s](const char* key, int* value) { s.integer(key, value, -kAnyInt, kAnyInt); };
  auto d = [&s](const char* key, double* value) { s.real(key, value, -kAnyReal, kAnyReal); };
  auto b = [&s](const char* key, bool* value) { s.flag(key, value); };
  const std::vector<RobustLossKind> losses = {RobustLossKind::kNone, RobustLossKind::kHuber, RobustLossKind::kCauchy};
  s.choice("mode", &o.mode, {SlidingWindowMode::kHybrid, SlidingWindowMode::kClassical, SlidingWindowMode::kFull});
  i("window_size", &o.window_size);
  d("max_imu_gap_s", &o.max_imu_gap_s);
  d("imu_gap_information_scale", &o.imu_gap_information_scale);
  d("imu_gated_information_scale", &o.imu_gated_information_scale);
  d("imu_hole.angular_acceleration_density", &o.imu_hole.angular_acceleration_density);
  d("imu_hole.jerk_density", &o.imu_hole.jerk_density);
  d("imu_gate_ratio", &o.imu_gate_ratio);
  d("imu_gate_confidence", &o.imu_gate_confidence);
  d("marginalization_eigenvalue_epsilon", &o.marginalization_eigenvalue_epsilon);
  s.choice("solver.linear_solver", &o.solver.linear_solver,
           {LinearSolverKind::kDenseSchur, LinearSolverKind::kSparseSchur, LinearSolverKind::kDenseQr,
            LinearSolverKind::kSparseNormalCholesky});
  i("solver.max_iterations", &o.solver.max_iterations);
  d("solver.max_solver_time_s", &o.solver.max_solver_time_s);
  i("solver.num_threads", &o.solver.num_threads);
  b("learned.use_predicted_variance", &o.learned.use_predicted_variance);
  d("learned.configured_translation_variance", &o.learned.configured_translation_variance);
  d("learned.configured_rotation_variance", &o.learned.configured_rotation_variance);
  d("learned.min_translation_variance", &o.learned.min_translation_variance);
  d("learned.translation_correlation_frames", &o.learned.translation_correlation_frames);
  d("learned.translation_bias_correlation_frames", &o.learned.translation_bias_correlation_frames);
  d("learned.translation_bias_fraction", &o.learned.translation_bias_fraction);
  d("learned.translation_bias_max_std_m", &o.learned.translation_bias_max_std_m);
  i("learned.translation_bias_whiteness_frames", &o.learned.translation_bias_whiteness_frames);
  i("learned.translation_bias_whiteness_min_samples", &o.learned.translation_bias_whiteness_min_samples);
  d("learned.min_rotation_variance", &o.learned.min_rotation_variance);
  d("learned.image_missing_variance_scale", &o.learned.image_missing_variance_scale);
  d("learned.imu_missing_variance_scale", &o.learned.imu_missing_variance_scale);
  s.choice("learned.gate", &o.learned.gate, {LearnedResidualOptions::Gate::kNone, LearnedResidualOptions::Gate::kVisual});
  d("learned.gate_min_weight", &o.learned.gate_min_weight);
  d("learned.gate_exponent", &o.learned.gate_exponent);
  s.choice("learned.loss", &o.learned.loss.kind, losses);
  d("learned.loss_scale", &o.learned.loss.scale);
  i("learned.rotation_consistency_frames", &o.learned.rotation_consistency_frames);
  i("learned.rotation_consistency_min_samples", &o.learned.rotation_consistency_min_samples);
  d("learned.gyro_measured_rotation_variance", &o.learned.gyro_measured_rotation_variance);
  d("learned.outlier_confidence", &o.learned.outlier_confidence);
  d("learned.outlier_velocity_std_mps", &o.learned.outlier_velocity_std_mps);
  i("learned.outlier_max_consecutive", &o.learned.outlier_max_consecutive);
  d("visual.pixel_noise_px", &o.visual.pixel_noise_px);
  i("visual.min_track_length", &o.visual.min_track_length);
  i("visual.max_features", &o.visual.max_features);
  d("visual.outlier_threshold_px", &o.visual.outlier_threshold_px);
  b("visual.marginalize_features", &o.visual.marginalize_features);
  b("visual.chi2_gating", &o.visual.chi2_gating);
  d("visual.chi2_confidence", &o.visual.chi2_confidence);
  d("visual.frame_outlier_fraction", &o.visual.frame_outlier_fraction);
  i("visual.frame_min_tracks", &o.visual.frame_min_tracks);
  d("visual.min_depth_m", &o.visual.triangulation.min_depth_m);
  d("visual.max_depth_m", &o.visual.triangulation.max_depth_m);
  s.choice("visual.loss", &o.visual.loss.kind, losses);
  d("visual.loss_scale", &o.visual.loss.scale);
  d("initial_std.attitude_rad", &o.initial_std.attitude_rad);
  d("initial_std.position_m", &o.initial_std.position_m);
  d("initial_std.velocity_mps", &o.initial_std.velocity_mps);
  d("initial_std.gyro_bias_radps", &o.initial_std.gyro_bias_radps);
  d("initial_std.accel_bias_mps2", &o.initial_std.accel_bias_mps2);
  d("initial_std.static_velocity_mps", &o.initial_std.static_velocity_mps);
  d("failure.max_speed_mps", &o.failure.max_speed_mps);
  d("failure.max_gyro_bias_radps", &o.failure.max_gyro_bias_radps);
  d("failure.max_accel_bias_mps2", &o.failure.max_accel_bias_mps2);
  d("failure.max_acceleration_mps2", &o.failure.max_acceleration_mps2);
  d("failure.max_imu_accel_mps2", &o.failure.max_imu_accel_mps2);
  d("failure.max_imu_gyro_radps", &o.failure.max_imu_gyro_radps);
  d("failure.reinit_std_inflation", &o.failure.reinit_std_inflation);
  d("failure.max_position_jump_m", &o.failure.max_position_jump_m);
  d("failure.max_mean_chi2", &o.failure.max_mean_chi2);
  i("failure.max_starved_frames", &o.failure.max_starved_frames);
  i("failure.learned_divergence_frames", &o.failure.learned_divergence_frames);
  i("failure.learned_divergence_rejections", &o.failure.learned_divergence_rejections);
  i("failure.starvation_min_observed", &o.failure.starvation_min_observed);
  i("failure.starvation_min_tracks", &o.failure.starvation_min_tracks);
  s.choice("initialization", &o.initialization,
           {InitializationMode::kStatic, InitializationMode::kDynamic, InitializationMode::kAuto});
  declareStaticInit(s, "static_init", o.static_init);
  declareDynamicInit(s, "dynamic_init", o.dynamic_init);
  declareZeroVelocity(s, "zero_velocity", o.zero_velocity);
  s.check([&o] { return findOptionsProblem(o); });
  return s;
}

SlidingWindowOptions readSection(const YAML::Node& root, const std::string& source, SlidingWindowOptions options) {
  if (root.IsDefined() && !root.IsNull() && !root.IsMap()) {
    throw InputError(source, config::lineOf(root), "", "expected a mapping with a `sliding_window` section");
  }
  schema(options).read(root.IsMap() ? root["sliding_window"] : YAML::Node(), source);
  return options;
}

}  // namespace

SlidingWindowOptions parseSlidingWindowOptions(const std::string& yaml_text, const std::string& source_name,
                                               SlidingWindowOptions defaults) {
  return readSection(config::loadText(yaml_text, source_name), source_name, std::move(defaults));
}

SlidingWindowOptions slidingWindowOptionsFor(const RigCalibration& rig) {
  SlidingWindowOptions options;
  options.imu_noise = rig.imu.noise;
  options.T_B_C = rig.camera.T_B_C;
  options.time_offset_ns = rig.camera.time_offset_ns;
  options.visual.focal_length_px = 0.5 * (rig.camera.intrinsics.fx + rig.camera.intrinsics.fy);
  return options;
}

SlidingWindowOptions loadSlidingWindowOptions(const std::filesystem::path& path, SlidingWindowOptions defaults) {
  return readSection(config::loadFile(path), path.string(), std::move(defaults));
}

std::string toYaml(const SlidingWindowOptions& options) {
  SlidingWindowOptions copy = options;  // the schema binds mutable pointers; printing reads only
  return "sliding_window:\n" + schema(copy).print(2);
}

}  // namespace ssf::optimizer
