// Zero-velocity factors of the sliding window: the stillness test of a new frame
// (zero_velocity_detector.h, the MSCKF's two votes) and, for a still frame, v = 0 and
// "no motion since the previous frame". Without them a camera at rest gives its tracks
// no parallax and the window drifts on the IMU alone.
#include <algorithm>
#include <cmath>

#include <ceres/normal_prior.h>

#include "sliding_window_problem.h"
#include "sliding_window_state.h"
#include "ssf/estimator/optimizer/relative_pose_factor.h"
#include "ssf/estimator/optimizer/sliding_window_estimator.h"

namespace ssf::optimizer {
namespace {

/// The buffered samples in (from, to].
std::vector<ImuSample> samplesBetween(const std::vector<ImuSample>& imu, TimestampNs from, TimestampNs to) {
  std::vector<ImuSample> samples;
  for (const ImuSample& s : imu) {
    if (s.t_ns > from && s.t_ns <= to) samples.push_back(s);
  }
  return samples;
}

/// r = A (x - b) on a speed-bias block [v, bg, ba], rows `first_row`..+2 of it.
std::unique_ptr<ceres::CostFunction> speedBiasPrior(int first_row, const Eigen::Vector3d& value, double std_dev) {
  ceres::Matrix A = ceres::Matrix::Zero(3, kSpeedBiasSize);
  A.block<3, 3>(0, first_row) = Eigen::Matrix3d::Identity() / std_dev;
  ceres::Vector b = ceres::Vector::Zero(kSpeedBiasSize);
  b.segment<3>(first_row) = value;
  return std::make_unique<ceres::NormalPrior>(A, b);
}

}  // namespace

bool SlidingWindowEstimator::stillSince(const WindowFrame& prev, WindowFrame& next,
                                        const FrameObservations& observations) {
  const std::vector<ImuSample> samples = samplesBetween(imu_, prev.t_imu_ns, next.t_imu_ns);
  // The window keeps no covariance: the test adds the prior's bias and attitude stds, an
  // upper bound on what the window knows after its start.
  const InitialStdOptions& s = options_.initial_std;
  const Eigen::Vector3d bias_attitude_var(s.gyro_bias_radps * s.gyro_bias_radps, s.accel_bias_mps2 * s.accel_bias_mps2,
                                          s.attitude_rad * s.attitude_rad);
  const bool still = zero_velocity_.detect(samples, frameState(prev), options_.imu_noise, bias_attitude_var,
                                           observations, options_.visual.focal_length_px);
  if (!still) return false;
  ++stats_.zero_velocity_frames;
  // Kept with the frame: the buffer drops these samples before the frame leaves the window.
  next.still_samples = samples.size();
  next.still_mean_gyro.setZero();
  for (const ImuSample& sample : samples) next.still_mean_gyro += sample.gyro;
  if (!samples.empty()) next.still_mean_gyro /= static_cast<double>(samples.size());
  return true;
}

void SlidingWindowEstimator::addZeroVelocityFactors(ProblemBuilder& builder, WindowFrame& prev, WindowFrame& frame) {
  const ZeroVelocityOptions& z = options_.zero_velocity;
  const ImuNoise& noise = options_.imu_noise;
  const double dt = nsToSeconds(frame.t_imu_ns - prev.t_imu_ns);
  const double v_std = zeroVelocityStdMps(noise, dt, z);
  builder.addOwned(speedBiasPrior(0, Eigen::Vector3d::Zero(), v_std), nullptr, {frame.speed_bias.data()});
  // No motion between the frames: the position moves at most v_std dt, the attitude by
  // the gyro white noise integrated over dt.
  const double p_std = v_std * std::max(dt, 1e-3);
  const double r_std = z.imu_noise_multiplier * noise.gyro_noise_density * std::sqrt(std::max(dt, 1e-3));
  Vector6d variance;
  variance << Eigen::Vector3d::Constant(p_std * p_std), Eigen::Vector3d::Constant(r_std * r_std);
  builder.addOwned(std::make_unique<RelativePoseFactor>(SE3(), RelativePoseFactor::sqrtInformationFromVariance(variance)),
                   nullptr, {prev.pose.data(), frame.pose.data()});
  if (!z.update_gyro_bias || frame.still_samples == 0) return;
  builder.addOwned(speedBiasPrior(3, frame.still_mean_gyro, zeroVelocityGyroStdRadps(noise, frame.still_samples, z)),
                   nullptr, {frame.speed_bias.data()});
}

}  // namespace ssf::optimizer
