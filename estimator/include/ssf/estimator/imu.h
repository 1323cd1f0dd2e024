#pragma once
// IMU sample and noise model (Kalibr / EuRoC sensor.yaml parameters).
#include <cmath>

#include <Eigen/Core>

#include "ssf/core/time.h"

namespace ssf {

/// One IMU reading in the body (= IMU) frame B.
struct ImuSample {
  TimestampNs t_ns = 0;                               ///< [ns]
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();    ///< angular velocity omega_B [rad/s]
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();   ///< specific force a_B = R_WB^T (p'' - g) [m/s^2]
};

/// Continuous-time noise densities, as in Kalibr's imu.yaml / EuRoC's sensor.yaml.
struct ImuNoise {
  double gyro_noise_density = 1.6968e-04;   ///< gyroscope white noise [rad/s/sqrt(Hz)]
  double gyro_random_walk = 1.9393e-05;     ///< gyroscope bias random walk [rad/s^2/sqrt(Hz)]
  double accel_noise_density = 2.0000e-03;  ///< accelerometer white noise [m/s^2/sqrt(Hz)]
  double accel_random_walk = 3.0000e-03;    ///< accelerometer bias random walk [m/s^3/sqrt(Hz)]
  double rate_hz = 200.0;                   ///< nominal sample rate [Hz]

  // Discrete forms for a step dt [s]: white noise sigma/sqrt(dt), bias step sigma_b*sqrt(dt).
  double gyroNoiseStd(double dt) const { return gyro_noise_density / std::sqrt(dt); }    ///< [rad/s]
  double accelNoiseStd(double dt) const { return accel_noise_density / std::sqrt(dt); }  ///< [m/s^2]
  double gyroBiasStepStd(double dt) const { return gyro_random_walk * std::sqrt(dt); }   ///< [rad/s]
  double accelBiasStepStd(double dt) const { return accel_random_walk * std::sqrt(dt); } ///< [m/s^2]
};

/// Gravity in the world frame W (z up) [m/s^2].
inline const Eigen::Vector3d kGravityW{0.0, 0.0, -9.81};

}  // namespace ssf
