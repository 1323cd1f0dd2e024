#pragma once
// Stillness detection for zero-velocity updates (ZUPT), two votes:
//  - IMU: over the samples since the previous frame, the bias-corrected gyro and the
//    accelerometer minus gravity in the current attitude are tested against zero with
//    a chi-square test whose variances come from the IMU noise model (white noise,
//    inflated by imu_noise_multiplier for vibration, plus the bias/attitude uncertainty);
//  - image: the median displacement of the features shared with the reference frame
//    (the last frame that was not declared still, so slow drift accumulates; or the
//    previous frame, disparity_from_last_frame) is below max_disparity_px. The IMU cannot tell rest from constant velocity; the image can.
// A frame with features but no usable reference is not still (no vote means no ZUPT),
// a frame without any features (no front end) relies on the IMU alone.
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "ssf/core/feature_frontend.h"
#include "ssf/estimator/imu.h"
#include "ssf/estimator/imu_state.h"

namespace ssf {

struct ZeroVelocityOptions {
  bool enabled = false;              ///< detect stillness and apply zero-velocity updates
  /// Multiplies the IMU noise densities in the stillness test and the update: a still
  /// platform vibrates (rotors, engine) far above the sensor's white noise. [-]
  double imu_noise_multiplier = 1.0;
  double chi2_confidence = 0.99;     ///< IMU test quantile [-]
  double chi2_multiplier = 1.0;      ///< scales the IMU test threshold; 0: IMU vote off (image only) [-]
  int min_imu_samples = 3;           ///< fewer samples since the last frame: no IMU vote, not still [-]
  double max_disparity_px = 1.0;     ///< median feature displacement from the reference frame [px]; 0: image vote off
  int min_common_features = 10;      ///< the image vote needs this many features shared with the reference [-]
  double max_speed_mps = 0.5;        ///< estimated speed above this is never declared still [m/s]
  /// Also use the mean gyro reading as a gyro-bias measurement. Off: on the simulated car
  /// (20 s, seed 7, a 3.8 s stop) it raised the rotation ATE from 0.089 to 0.146 deg.
  bool update_gyro_bias = false;
  /// Velocity measurement std = velocity_noise_multiplier * imu_noise_multiplier *
  /// accel_noise_density * sqrt(frame interval): the velocity white accelerometer noise
  /// integrates to over the interval. [-]
  double velocity_noise_multiplier = 1.0;
  /// Only until the first frame found moving after (re)initialization: holds a
  /// stationary start with a loose IMU vote (a large imu_noise_multiplier for a
  /// vibrating platform) that would be unsafe in flight.
  bool only_at_start = false;
  /// Image vote against the previous frame instead of the last moving one: blind to
  /// motion below max_disparity_px per frame, but robust to the slow creep and
  /// re-anchoring jumps of real KLT tracks over a long stillness.
  bool disparity_from_last_frame = false;
};

/// The estimators' default (MsckfOptions, SlidingWindowOptions): on, until the first frame
/// found moving after each (re)initialization, with the IMU vote loose enough for a
/// vibrating platform on the ground (the real V1_01 excerpt at rest: IMU statistic ~30x
/// its threshold at the sensor's noise, ~0.4x at multiplier 30) and the image vote against
/// the previous frame (the tracks of a still real camera creep and re-anchor). So loose an
/// IMU vote is unsafe in flight, hence only at the start.
ZeroVelocityOptions startOnlyZeroVelocity();

/// Std of the velocity measurement v_W = 0 over a frame interval: the velocity the
/// (inflated) accelerometer white noise integrates to over it. [m/s]
double zeroVelocityStdMps(const ImuNoise& noise, double interval_s, const ZeroVelocityOptions& options);

/// Std of the mean of `samples` gyro readings at the nominal rate (the gyro-bias measurement). [rad/s]
double zeroVelocityGyroStdRadps(const ImuNoise& noise, std::size_t samples, const ZeroVelocityOptions& options);

/// Outcome of the IMU vote.
struct ImuStillnessTest {
  bool passed = false;
  double statistic = 0.0;   ///< sum of normalized squared residuals [-]
  int dof = 0;
  double threshold = 0.0;
};

/// The IMU vote over `samples` (readings in the body frame) at state `state`.
/// `bias_attitude_var`: [gyro bias, accel bias, attitude] variances (largest diagonal
/// entries of the covariance), added to the per-sample white-noise variances.
ImuStillnessTest imuStillnessTest(const std::vector<ImuSample>& samples, const ImuState& state, const ImuNoise& noise,
                                  const Eigen::Vector3d& bias_attitude_var, const ZeroVelocityOptions& options);

struct FrameDisparity {
  double median_px = 0.0;   ///< median displacement of the shared features [px]
  int common = 0;           ///< features shared by both frames
};

/// Median displacement of the features (ids) both frames share, in pixels.
FrameDisparity medianDisparity(const FrameObservations& reference, const FrameObservations& current, double focal_px);

/// The per-frame decision; keeps the reference frame of the image vote.
class ZeroVelocityDetector {
 public:
  explicit ZeroVelocityDetector(ZeroVelocityOptions options = {}) : options_(options) {}

  /// True when both votes say still. Call once per frame with an image (observations
  /// may be empty); afterwards the frame becomes the reference unless it was still.
  bool detect(const std::vector<ImuSample>& samples, const ImuState& state, const ImuNoise& noise,
              const Eigen::Vector3d& bias_attitude_var, const FrameObservations& observations, double focal_px);
  void reset() {
    reference_.reset();
    moved_ = false;
  }

  const ImuStillnessTest& lastImuTest() const { return imu_test_; }
  const FrameDisparity& lastDisparity() const { return disparity_; }

 private:
  bool imageVote(const FrameObservations& observations, double focal_px);

  ZeroVelocityOptions options_;
  std::optional<FrameObservations> reference_;
  ImuStillnessTest imu_test_;
  FrameDisparity disparity_;
  bool moved_ = false;   ///< a frame with a reference was found moving since reset()
};

}  // namespace ssf
