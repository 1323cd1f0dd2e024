#pragma once
// A platform at rest (tilted, biased IMU with white noise) and a static camera seeing
// fixed landmarks with pixel noise, for the zero-velocity tests of both estimators.
#include <random>
#include <utility>
#include <vector>

#include "ssf/core/feature_frontend.h"
#include "ssf/estimator/imu.h"
#include "ssf/estimator/imu_state.h"

namespace ssf::test {

struct StillSequence {
  std::vector<ImuSample> imu;
  std::vector<std::pair<TimestampNs, FrameObservations>> frames;   ///< 20 Hz from 0.05 s
  ImuState truth;
  Eigen::Vector3d gyro_bias{0.002, -0.001, 0.0015};
  Eigen::Vector3d accel_bias{0.01, -0.02, 0.015};
};

inline StillSequence makeStillSequence(double duration_s, const ImuNoise& noise, double pixel_noise_px, double focal_px) {
  StillSequence seq;
  seq.truth.q_W_B = Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d(1.0, 2.0, 0.0).normalized()));
  seq.truth.p_W_B = Eigen::Vector3d(1.0, -2.0, 0.5);
  const Eigen::Vector3d bg = seq.gyro_bias, ba = seq.accel_bias;
  std::mt19937_64 rng(42);
  std::normal_distribution<double> normal(0.0, 1.0);
  auto noise3 = [&](double s) { return Eigen::Vector3d(s * normal(rng), s * normal(rng), s * normal(rng)); };
  const double dt = 1.0 / noise.rate_hz;
  const Eigen::Vector3d f_B = seq.truth.q_W_B.conjugate() * (-kGravityW);
  for (int k = 0; k * dt <= duration_s + 0.1; ++k) {
    seq.imu.push_back({secondsToNs(k * dt), bg + noise3(noise.gyroNoiseStd(dt)), f_B + ba + noise3(noise.accelNoiseStd(dt))});
  }
  std::uniform_real_distribution<double> lateral(-0.6, 0.6), depth(3.0, 8.0);
  std::vector<Eigen::Vector3d> points_C;  // the camera is the body here (T_B_C = identity)
  for (int i = 0; i < 60; ++i) points_C.emplace_back(lateral(rng), lateral(rng), 1.0);
  for (Eigen::Vector3d& p : points_C) p *= depth(rng);
  const double px_std = pixel_noise_px / focal_px;
  for (int f = 1; f * 0.05 <= duration_s; ++f) {
    FrameObservations obs;
    for (std::size_t i = 0; i < points_C.size(); ++i) {
      const Eigen::Vector2d xy = points_C[i].head<2>() / points_C[i].z();
      obs.push_back({i, xy + Eigen::Vector2d(px_std * normal(rng), px_std * normal(rng))});
    }
    seq.frames.emplace_back(secondsToNs(f * 0.05), std::move(obs));
  }
  return seq;
}

}  // namespace ssf::test
