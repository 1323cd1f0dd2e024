#pragma once
// Static initialization: a still platform measures gravity (mean specific force)
// and the gyroscope bias (mean angular rate). Yaw is unobservable and set to 0
// (world x along the body x axis projected onto the horizontal plane).
//
// The IMU alone cannot tell a still platform from one moving at constant velocity or
// swaying gently (a car cruising, a MAV in smooth flight: both pass the std tests), so
// estimators with a camera also check the image (OpenVINS's disparity test): over the
// same window the features must not move (featureDisparity()).
#include <optional>
#include <string>
#include <vector>

#include "ssf/core/feature_frontend.h"
#include "ssf/estimator/imu.h"
#include "ssf/estimator/imu_state.h"

namespace ssf {

struct StaticInitOptions {
  double window_s = 1.0;           ///< still window needed before initializing [s]
  double max_accel_std = 1.5;      ///< per-axis accelerometer std above which the platform moves [m/s^2];
                                   ///< high because rotor vibration on a still MAV reaches ~0.9 (EuRoC V1_01)
  double max_gyro_std = 0.1;       ///< per-axis gyroscope std above which the platform moves [rad/s]
  double gravity_tolerance = 0.5;  ///< allowed | |mean accel| - 9.81 | [m/s^2]
  double max_disparity_px = 1.5;   ///< mean feature displacement over the window above which the camera moves [px]
  int min_common_features = 10;    ///< fewer shared features than this (of a frame that had more) also means motion [-]
};

struct StaticInitResult {
  std::optional<ImuState> state;   ///< set when the window was still; t_ns = last sample
  std::string reason;              ///< why not, otherwise empty
};

/// Tries to initialize from the samples in [last.t_ns - window_s, last.t_ns].
StaticInitResult initializeStatic(const std::vector<ImuSample>& samples, const StaticInitOptions& options = {});

struct FeatureDisparity {
  double mean_px = 0.0;   ///< mean displacement of the shared features [px]
  int common = 0;         ///< features (ids) seen in both frames
};

/// Displacement of the features two frames share (normalized coordinates times `focal_px`).
FeatureDisparity featureDisparity(const FrameObservations& first, const FrameObservations& last, double focal_px);

/// Empty when the two frames (the first and last of the still window) show a still
/// camera, else why not: shared features moved more than max_disparity_px on average,
/// or most of the first frame's features (at least min_common_features) were lost.
std::string visualMotionReason(const FrameObservations& first, const FrameObservations& last, double focal_px,
                               const StaticInitOptions& options);

}  // namespace ssf
