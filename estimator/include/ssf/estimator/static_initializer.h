#pragma once
// Static initialization: a still platform measures gravity (mean specific force)
// and the gyroscope bias (mean angular rate). Yaw is unobservable and set to 0
// (world x along the body x axis projected onto the horizontal plane).
#include <optional>
#include <string>
#include <vector>

#include "ssf/estimator/imu.h"
#include "ssf/estimator/imu_state.h"

namespace ssf {

struct StaticInitOptions {
  double window_s = 1.0;           ///< still window needed before initializing [s]
  double max_accel_std = 1.5;      ///< per-axis accelerometer std above which the platform moves [m/s^2];
                                   ///< high because rotor vibration on a still MAV reaches ~0.9 (EuRoC V1_01)
  double max_gyro_std = 0.1;       ///< per-axis gyroscope std above which the platform moves [rad/s]
  double gravity_tolerance = 0.5;  ///< allowed | |mean accel| - 9.81 | [m/s^2]
};

struct StaticInitResult {
  std::optional<ImuState> state;   ///< set when the window was still; t_ns = last sample
  std::string reason;              ///< why not, otherwise empty
};

/// Tries to initialize from the samples in [last.t_ns - window_s, last.t_ns].
StaticInitResult initializeStatic(const std::vector<ImuSample>& samples, const StaticInitOptions& options = {});

}  // namespace ssf
