#pragma once
// Synthetic test inputs shared by the degradations tests.
#include <cmath>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "ssf/degradations/random.h"
#include "ssf/estimator/imu.h"

namespace ssf::test {

/// Random texture with every value in [lo, hi] (so fills of 0 and salt/pepper are visible).
inline cv::Mat texturedImage(int width, int height, int lo, int hi, std::uint64_t seed) {
  cv::Mat image(height, width, CV_8UC1);
  CounterRng rng{seed, 99};
  for (int r = 0; r < height; ++r) {
    for (int c = 0; c < width; ++c) image.at<std::uint8_t>(r, c) = static_cast<std::uint8_t>(lo + rng.below(hi - lo + 1));
  }
  return image;
}

/// Gyro of a tumbling body: three incommensurate sinusoids per axis [rad/s].
inline Eigen::Vector3d movingGyro(double t) {
  return {0.8 * std::sin(2.1 * t) + 0.3 * std::sin(13.0 * t + 0.4), 0.6 * std::cos(3.3 * t) + 0.25 * std::sin(17.0 * t),
          0.5 * std::sin(1.3 * t + 1.0) + 0.2 * std::cos(11.0 * t)};
}
inline Eigen::Vector3d movingAccel(double t) {
  return {1.5 * std::sin(1.7 * t) + 0.5 * std::sin(9.0 * t), 1.2 * std::cos(2.6 * t), 9.81 + 0.8 * std::sin(4.1 * t)};
}

/// 200 Hz stream from t0 for `seconds`, moving or static (static: gravity only).
inline std::vector<ImuSample> syntheticImu(TimestampNs t0, double seconds, bool moving) {
  std::vector<ImuSample> imu;
  const TimestampNs dt = 5'000'000;
  for (TimestampNs t = t0; t <= t0 + secondsToNs(seconds); t += dt) {
    const double ts = nsToSeconds(t - t0);
    ImuSample s;
    s.t_ns = t;
    s.gyro = moving ? movingGyro(ts) : Eigen::Vector3d::Zero();
    s.accel = moving ? movingAccel(ts) : Eigen::Vector3d(0, 0, 9.81);
    imu.push_back(s);
  }
  return imu;
}

/// Frame times at `rate_hz` starting at t0 (camera clock).
inline std::vector<TimestampNs> frameTimes(TimestampNs t0, std::size_t count, double rate_hz) {
  std::vector<TimestampNs> times;
  for (std::size_t k = 0; k < count; ++k) times.push_back(t0 + secondsToNs(static_cast<double>(k) / rate_hz));
  return times;
}

}  // namespace ssf::test
