// The one place the MSCKF's YAML settings are parsed and printed.
#include "ssf/estimator/msckf_config.h"

#include "ssf/core/config_reader.h"
#include "ssf/estimator/initialization_config.h"

namespace ssf {
namespace {

constexpr int kMany = 1'000'000;
constexpr double kBelowOne = 1.0 - 1e-12;  // confidences are probabilities below 1

// Every tunable MSCKF setting, declared once: the reader, its checks and the printer.
config::Schema schema(MsckfEstimatorOptions& o) {
  MsckfOptions& f = o.filter;
  config::Schema s("msckf");
  s.choice("initialization", &o.initialization,
           {InitializationMode::kStatic, InitializationMode::kDynamic, InitializationMode::kAuto})
      .integer("max_clones", &f.max_clones, 2, 1000)
      .integer("max_features_per_update", &f.max_features_per_update, 1, kMany)
      .integer("min_track_length", &f.min_track_length, 2, 1000, "frames")
      .real("pixel_noise_px", &f.pixel_noise_px, 1e-6, 1e3, "px")
      .flag("chi2_gating", &f.chi2_gating)
      .real("chi2_confidence", &f.chi2_confidence, 0.5, kBelowOne)
      .real("chi2_multiplier", &f.chi2_multiplier, 1e-6, 1e6)
      .flag("first_estimate_jacobians", &f.first_estimate_jacobians)
      .flag("estimate_extrinsic", &f.estimate_extrinsic)
      .flag("estimate_time_offset", &f.estimate_time_offset);
  s.real("triangulation.min_depth_m", &f.triangulation.min_depth_m, 0.0, 1e6, "m")
      .real("triangulation.max_depth_m", &f.triangulation.max_depth_m, 1e-3, 1e6, "m")
      .real("triangulation.max_condition", &f.triangulation.max_condition, 1.0, 1e15)
      .real("triangulation.max_rms_residual", &f.triangulation.max_rms_residual, 1e-9, 1.0, "normalized image units");
  s.real("initial_std.attitude_rad", &f.initial_std.attitude_rad, 1e-9, 10.0, "rad")
      .real("initial_std.yaw_rad", &f.initial_std.yaw_rad, 1e-9, 10.0, "rad")
      .real("initial_std.position_m", &f.initial_std.position_m, 1e-9, 1e6, "m")
      .real("initial_std.velocity_mps", &f.initial_std.velocity_mps, 1e-9, 1e3, "m/s")
      .real("initial_std.gyro_bias_radps", &f.initial_std.gyro_bias_radps, 1e-9, 10.0, "rad/s")
      .real("initial_std.accel_bias_mps2", &f.initial_std.accel_bias_mps2, 1e-9, 100.0, "m/s^2");
  s.real("relative_pose.variance_scale", &f.relative_pose.variance_scale, 1e-9, 1e9)
      .real("relative_pose.missing_input_variance_scale", &f.relative_pose.missing_input_variance_scale, 1.0, 1e9)
      .flag("relative_pose.chi2_gating", &f.relative_pose.chi2_gating)
      .real("relative_pose.chi2_multiplier", &f.relative_pose.chi2_multiplier, 1e-6, 1e6);
  s.flag("consistency.enabled", &f.consistency.enabled)
      .real("consistency.window_s", &f.consistency.window_s, 0.1, 3600.0, "s")
      .integer("consistency.min_dof", &f.consistency.min_dof, 1, kMany)
      .real("consistency.nis_false_alarm", &f.consistency.nis_false_alarm, 1e-15, 0.5, "probability")
      .real("consistency.max_nis_ratio", &f.consistency.max_nis_ratio, 0.0, 1e6)
      .integer("consistency.min_reference_frames", &f.consistency.min_reference_frames, 1, kMany, "frames")
      .real("consistency.max_rejected_share", &f.consistency.max_rejected_share, 0.0, 1.0)
      .integer("consistency.min_gated", &f.consistency.min_gated, 1, kMany)
      .real("consistency.reinit_velocity_std_mps", &f.consistency.reinit_velocity_std_mps, 0.0, 1e3, "m/s");
  declareZeroVelocity(s, "zero_velocity", f.zero_velocity);
  declareStaticInit(s, "static_init", o.static_init);
  declareDynamicInit(s, "dynamic_init", o.dynamic_init);
  return s;
}

}  // namespace

MsckfEstimatorOptions msckfOptionsFor(const RigCalibration& rig) {
  MsckfEstimatorOptions msckf;
  msckf.filter.imu_noise = rig.imu.noise;
  msckf.filter.T_B_C = rig.camera.T_B_C;
  msckf.filter.time_offset_ns = rig.camera.time_offset_ns;
  msckf.filter.focal_length_px = 0.5 * (rig.camera.intrinsics.fx + rig.camera.intrinsics.fy);
  return msckf;
}

void applyMsckfConfig(const std::string& path, MsckfEstimatorOptions& options) {
  const YAML::Node root = config::loadFile(path);
  if (root.IsMap()) schema(options).read(root["msckf"], path);
}

std::string msckfConfigYaml(const MsckfEstimatorOptions& options) {
  MsckfEstimatorOptions copy = options;  // the schema binds mutable pointers; printing reads only
  return "msckf:\n" + schema(copy).print(2);
}

}  // namespace ssf
