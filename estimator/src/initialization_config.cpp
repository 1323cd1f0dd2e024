#include "ssf/estimator/initialization_config.h"

namespace ssf {
namespace {

constexpr int kMany = 1'000'000;
constexpr double kBelowOne = 1.0 - 1e-12;  // confidences are probabilities below 1

std::string join(const std::string& section, const char* key) { return section + "." + key; }

}  // namespace

void declareStaticInit(config::Schema& s, const std::string& section, StaticInitOptions& o) {
  s.real(join(section, "window_s"), &o.window_s, 0.05, 3600.0, "s")
      .real(join(section, "max_accel_std"), &o.max_accel_std, 0.0, 1e3, "m/s^2")
      .real(join(section, "max_gyro_std"), &o.max_gyro_std, 0.0, 1e3, "rad/s")
      .real(join(section, "gravity_tolerance"), &o.gravity_tolerance, 0.0, 1e3, "m/s^2");
}

void declareDynamicInit(config::Schema& s, const std::string& section, DynamicInitOptions& o) {
  s.real(join(section, "window_s"), &o.window_s, 0.1, 3600.0, "s")
      .integer(join(section, "min_frames"), &o.min_frames, 3, kMany)
      .integer(join(section, "min_features"), &o.min_features, 1, kMany)
      .integer(join(section, "min_observations"), &o.min_observations, 2, kMany)
      .real(join(section, "min_parallax_deg"), &o.min_parallax_deg, 0.0, 90.0, "deg")
      .real(join(section, "max_gravity_error"), &o.max_gravity_error, 1e-6, 1e3, "m/s^2")
      .real(join(section, "max_reprojection_rms_px"), &o.max_reprojection_rms_px, 1e-6, 1e4, "px")
      .real(join(section, "pixel_std_px"), &o.pixel_std_px, 1e-6, 1e3, "px")
      .real(join(section, "attitude_std_rad"), &o.attitude_std_rad, 1e-9, 10.0, "rad")
      .real(join(section, "velocity_std_mps"), &o.velocity_std_mps, 1e-9, 1e3, "m/s");
}

void declareZeroVelocity(config::Schema& s, const std::string& section, ZeroVelocityOptions& o) {
  s.flag(join(section, "enabled"), &o.enabled)
      .real(join(section, "imu_noise_multiplier"), &o.imu_noise_multiplier, 1e-6, 1e6)
      .real(join(section, "chi2_confidence"), &o.chi2_confidence, 0.5, kBelowOne)
      .real(join(section, "chi2_multiplier"), &o.chi2_multiplier, 0.0, 1e6)
      .integer(join(section, "min_imu_samples"), &o.min_imu_samples, 1, kMany)
      .real(join(section, "max_disparity_px"), &o.max_disparity_px, 0.0, 1e4, "px")
      .integer(join(section, "min_common_features"), &o.min_common_features, 1, kMany)
      .real(join(section, "max_speed_mps"), &o.max_speed_mps, 0.0, 1e3, "m/s")
      .flag(join(section, "update_gyro_bias"), &o.update_gyro_bias)
      .real(join(section, "velocity_noise_multiplier"), &o.velocity_noise_multiplier, 1e-6, 1e6)
      .flag(join(section, "only_at_start"), &o.only_at_start)
      .flag(join(section, "disparity_from_last_frame"), &o.disparity_from_last_frame);
}

}  // namespace ssf
