// IMU noise model: discrete conversions against hand-computed values, and the statistics
// of simulated noise against the continuous-time densities they come from.
#include "ssf/estimator/imu.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace ssf {
namespace {

TEST(ImuNoise, DiscreteConversionsMatchHandComputedValues) {
  ImuNoise noise;
  noise.gyro_noise_density = 2.0e-4;
  noise.gyro_random_walk = 3.0e-5;
  noise.accel_noise_density = 4.0e-3;
  noise.accel_random_walk = 5.0e-3;
  // dt = 0.01 s, sqrt(dt) = 0.1: white sigma / 0.1 = 10 sigma; bias step sigma_b * 0.1.
  EXPECT_NEAR(noise.gyroNoiseStd(0.01), 2.0e-3, 1e-18);
  EXPECT_NEAR(noise.accelNoiseStd(0.01), 4.0e-2, 1e-17);
  EXPECT_NEAR(noise.gyroBiasStepStd(0.01), 3.0e-6, 1e-20);
  EXPECT_NEAR(noise.accelBiasStepStd(0.01), 5.0e-4, 1e-19);
  // dt = 0.04 s, sqrt(dt) = 0.2: 2e-4 / 0.2 = 1e-3;  3e-5 * 0.2 = 6e-6.
  EXPECT_NEAR(noise.gyroNoiseStd(0.04), 1.0e-3, 1e-18);
  EXPECT_NEAR(noise.gyroBiasStepStd(0.04), 6.0e-6, 1e-20);

  // EuRoC's sensor.yaml at 200 Hz (dt = 0.005 s, 1 / sqrt(dt) = sqrt(200) = 14.142135623731):
  //   gyro  1.6968e-4 * 14.142135623731 = 2.39963757263e-3 rad/s
  //   bias  1.9393e-5 / 14.142135623731 = 1.37129218076e-6 rad/s
  //   accel 2.0e-3    * 14.142135623731 = 2.82842712475e-2 m/s^2
  //   bias  3.0e-3    / 14.142135623731 = 2.12132034356e-4 m/s^2
  const ImuNoise euroc;
  const double dt = 1.0 / 200.0;
  EXPECT_NEAR(euroc.gyroNoiseStd(dt), 2.39963757263e-3, 1e-14);
  EXPECT_NEAR(euroc.gyroBiasStepStd(dt), 1.37129218076e-6, 1e-17);
  EXPECT_NEAR(euroc.accelNoiseStd(dt), 2.82842712475e-2, 1e-13);
  EXPECT_NEAR(euroc.accelBiasStepStd(dt), 2.12132034356e-4, 1e-15);
}

/// Sample mean and variance of the end points of `walks` independent random walks of
/// `steps` Gaussian steps of std `step_std`.
struct WalkStatistics {
  double mean = 0.0;
  double variance = 0.0;
};

WalkStatistics simulateRandomWalk(double step_std, int steps, int walks, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  double sum = 0.0, sum_sq = 0.0;
  for (int w = 0; w < walks; ++w) {
    double b = 0.0;
    for (int k = 0; k < steps; ++k) b += step_std * n(rng);
    sum += b;
    sum_sq += b * b;
  }
  WalkStatistics s;
  s.mean = sum / walks;
  s.variance = (sum_sq - walks * s.mean * s.mean) / (walks - 1);
  return s;
}

TEST(ImuNoise, SimulatedBiasRandomWalkHasVarianceSigmaSquaredTimesT) {
  const ImuNoise noise;  // EuRoC values
  const double dt = 1.0 / noise.rate_hz;
  // 4000 walks: the sample variance has relative std sqrt(2/4000) = 2.2 %, so 10 % is 4.5 sigma.
  constexpr int kWalks = 4000;
  std::mt19937_64 rng(20261213);
  for (double T : {1.0, 5.0}) {
    const int steps = static_cast<int>(std::lround(T / dt));
    const WalkStatistics gyro = simulateRandomWalk(noise.gyroBiasStepStd(dt), steps, kWalks, rng);
    const double expected_gyro = noise.gyro_random_walk * noise.gyro_random_walk * T;
    EXPECT_NEAR(gyro.variance / expected_gyro, 1.0, 0.10) << "T = " << T;
    EXPECT_LT(std::abs(gyro.mean), 5.0 * std::sqrt(expected_gyro / kWalks));
    const WalkStatistics accel = simulateRandomWalk(noise.accelBiasStepStd(dt), steps, kWalks, rng);
    const double expected_accel = noise.accel_random_walk * noise.accel_random_walk * T;
    EXPECT_NEAR(accel.variance / expected_accel, 1.0, 0.10) << "T = " << T;
  }
}

TEST(ImuNoise, IntegratedWhiteNoiseHasVarianceSigmaSquaredTimesT) {
  // Angle random walk: sum of (white sample * dt) over T has variance sigma^2 T, whatever dt.
  const ImuNoise noise;
  constexpr int kWalks = 4000;
  constexpr double T = 2.0;
  std::mt19937_64 rng(7);
  for (double rate_hz : {100.0, 400.0}) {
    const double dt = 1.0 / rate_hz;
    const int steps = static_cast<int>(std::lround(T / dt));
    const WalkStatistics angle = simulateRandomWalk(noise.gyroNoiseStd(dt) * dt, steps, kWalks, rng);
    const double expected = noise.gyro_noise_density * noise.gyro_noise_density * T;
    EXPECT_NEAR(angle.variance / expected, 1.0, 0.10) << "rate " << rate_hz << " Hz";
  }
}

}  // namespace
}  // namespace ssf
