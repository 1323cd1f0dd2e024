#pragma once
// IMU readings from a trajectory's analytic derivatives:
//   omega_B = (R_W_B^T dR_W_B/dt)^vee + b_g + n_g,
//   a_B     = R_W_B^T (a_W - g_W)     + b_a + n_a,   g_W = (0, 0, -9.81),
// with discrete white noise n ~ N(0, sigma^2 / dt) and biases that random-walk by
// N(0, sigma_b^2 dt) per step (the discrete forms of the sensor.yaml densities).
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "ssf/estimator/imu.h"
#include "ssf/core/time.h"
#include "ssf/simulator/kinematic_trajectory.h"

namespace ssf::simulator {

struct ImuSynthesisOptions {
  ImuNoise noise;                      ///< densities and rate_hz (the sample rate) of the simulated IMU
  bool add_noise = true;               ///< false: exact readings, biases held at their initial values
  double gyro_bias_initial_std = 0.0;  ///< std of each initial gyro bias component [rad/s]
  double accel_bias_initial_std = 0.0; ///< std of each initial accel bias component [m/s^2]
  std::uint64_t seed = 1;              ///< seed of every noise and bias draw
};

/// Samples plus the true biases each one carries (for the ground truth).
struct SynthesizedImu {
  std::vector<ImuSample> samples;
  std::vector<Eigen::Vector3d> gyro_bias;   ///< [rad/s], one per sample
  std::vector<Eigen::Vector3d> accel_bias;  ///< [m/s^2], one per sample
};

/// Noise-free reading at trajectory time t_s [s] (no bias).
ImuSample idealImuReading(const KinematicTrajectory& trajectory, double t_s);

/// Samples at t_k = t0 + k * round(1e9 / rate_hz) ns for every t_k in the trajectory's span;
/// `t0_ns` is the timestamp of trajectory time startTime(). Throws std::invalid_argument on
/// a non-positive rate or negative densities.
SynthesizedImu synthesizeImu(const KinematicTrajectory& trajectory, TimestampNs t0_ns,
                             const ImuSynthesisOptions& options);

}  // namespace ssf::simulator
