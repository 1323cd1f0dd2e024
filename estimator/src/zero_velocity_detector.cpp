#include "ssf/estimator/zero_velocity_detector.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "ssf/core/chi_square.h"

namespace ssf {

ZeroVelocityOptions startOnlyZeroVelocity() {
  ZeroVelocityOptions options;
  options.enabled = true;
  options.imu_noise_multiplier = 30.0;
  options.only_at_start = true;
  options.disparity_from_last_frame = true;
  return options;
}

double zeroVelocityStdMps(const ImuNoise& noise, double interval_s, const ZeroVelocityOptions& options) {
  return options.velocity_noise_multiplier * options.imu_noise_multiplier * noise.accel_noise_density *
         std::sqrt(std::max(interval_s, 1e-3));
}

double zeroVelocityGyroStdRadps(const ImuNoise& noise, std::size_t samples, const ZeroVelocityOptions& options) {
  // Std of the mean of n white samples at the nominal rate: density * sqrt(rate / n).
  return options.imu_noise_multiplier * noise.gyro_noise_density *
         std::sqrt(noise.rate_hz / static_cast<double>(std::max<std::size_t>(samples, 1)));
}

ImuStillnessTest imuStillnessTest(const std::vector<ImuSample>& samples, const ImuState& state, const ImuNoise& noise,
                                  const Eigen::Vector3d& bias_attitude_var, const ZeroVelocityOptions& options) {
  ImuStillnessTest test;
  if (static_cast<int>(samples.size()) < std::max(1, options.min_imu_samples)) return test;
  // Per-sample white-noise variance at the nominal rate, inflated for vibration.
  const double dt = 1.0 / noise.rate_hz;
  const double m2 = options.imu_noise_multiplier * options.imu_noise_multiplier;
  const double g = kGravityW.norm();
  const double var_g = m2 * noise.gyroNoiseStd(dt) * noise.gyroNoiseStd(dt) + bias_attitude_var(0);
  const double var_a = m2 * noise.accelNoiseStd(dt) * noise.accelNoiseStd(dt) + bias_attitude_var(1) + g * g * bias_attitude_var(2);
  // At rest the accelerometer reads the reaction to gravity: R_W_B^T (0 - g_W).
  const Eigen::Vector3d expected_accel = state.q_W_B.conjugate() * (-kGravityW);
  for (const ImuSample& s : samples) {
    test.statistic += (s.gyro - state.gyro_bias).squaredNorm() / var_g;
    test.statistic += (s.accel - state.accel_bias - expected_accel).squaredNorm() / var_a;
  }
  test.dof = 6 * static_cast<int>(samples.size());
  test.threshold = options.chi2_multiplier * chiSquareQuantile(options.chi2_confidence, test.dof);
  test.passed = options.chi2_multiplier <= 0.0 || test.statistic < test.threshold;
  return test;
}

FrameDisparity medianDisparity(const FrameObservations& reference, const FrameObservations& current, double focal_px) {
  std::unordered_map<std::uint64_t, Eigen::Vector2d> before;
  for (const FeatureObservation& o : reference) before.emplace(o.id, o.xy);
  std::vector<double> moved;
  for (const FeatureObservation& o : current) {
    const auto it = before.find(o.id);
    if (it != before.end()) moved.push_back(focal_px * (o.xy - it->second).norm());
  }
  FrameDisparity d;
  d.common = static_cast<int>(moved.size());
  if (moved.empty()) return d;
  const auto mid = moved.begin() + static_cast<std::ptrdiff_t>(moved.size() / 2);
  std::nth_element(moved.begin(), mid, moved.end());
  d.median_px = *mid;
  return d;
}

bool ZeroVelocityDetector::imageVote(const FrameObservations& observations, double focal_px) {
  disparity_ = {};
  if (options_.max_disparity_px <= 0.0) return true;
  if (observations.empty() && (!reference_ || reference_->empty())) return true;  // no front end: IMU only
  if (!reference_) return false;
  disparity_ = medianDisparity(*reference_, observations, focal_px);
  // Losing most tracks means the view changed.
  return disparity_.common >= options_.min_common_features && disparity_.median_px < options_.max_disparity_px;
}

bool ZeroVelocityDetector::detect(const std::vector<ImuSample>& samples, const ImuState& state, const ImuNoise& noise,
                                  const Eigen::Vector3d& bias_attitude_var, const FrameObservations& observations,
                                  double focal_px) {
  imu_test_ = imuStillnessTest(samples, state, noise, bias_attitude_var, options_);
  const bool slow = state.v_W.norm() < options_.max_speed_mps;
  // Evaluate both votes so that the diagnostics of each are current.
  const bool image_still = imageVote(observations, focal_px);
  const bool allowed = !(options_.only_at_start && moved_);
  const bool still = options_.enabled && allowed && slow && imu_test_.passed && image_still;
  // The first frame has nothing to compare with; a later moving frame ends the start.
  if (!still && reference_) moved_ = true;
  if (!still || options_.disparity_from_last_frame) reference_ = observations;
  return still;
}

}  // namespace ssf
