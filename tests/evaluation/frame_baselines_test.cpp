// Baselines of the per-frame table (frame_baselines.h): constant velocity against
// hand-computed errors, gyro integration against the analytic rotation of a constant
// rate (also across a missing IMU window and with frame times between samples).
#include "ssf/evaluation/frame_baselines.h"

#include <cmath>

#include <gtest/gtest.h>

#include "ssf/core/so3.h"

namespace ssf::evaluation {
namespace {

constexpr double kDeg = 180.0 / M_PI;
constexpr TimestampNs kMs = 1'000'000;

SE3 step(double x) { return SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(x, 0, 0)); }

TEST(FrameBaselines, ConstantVelocityPredictsThePreviousTrueMotion) {
  // True steps 1, 2, 4 m, then a pair without ground truth, then 4 m again.
  const std::vector<std::optional<SE3>> truth = {step(1), step(2), step(4), std::nullopt, step(4)};
  const auto predicted = constantVelocityPredictions(truth);
  ASSERT_EQ(predicted.size(), truth.size());
  EXPECT_FALSE(predicted[0].t_prev_curr);  // nothing before the first pair
  ASSERT_TRUE(predicted[1].t_prev_curr);
  EXPECT_DOUBLE_EQ(predicted[1].t_prev_curr->x(), 1.0);
  EXPECT_FALSE(predicted[4].t_prev_curr);  // its predecessor had no ground truth
  const FrameRelativeErrors e = scoreRelativeMotions(truth, predicted);
  // Samples: pairs 0, 1, 2, 4 (3 has no truth); missing 0 and 4; errors |2-1|, |4-2|.
  EXPECT_EQ(e.summary.pairs, 4u);
  EXPECT_EQ(e.summary.missing_translation, 2u);
  EXPECT_NEAR(e.summary.translation_m.mean, 1.5, 1e-12);
  EXPECT_NEAR(e.summary.translation_m.rmse, std::sqrt(2.5), 1e-12);
  EXPECT_NEAR(e.summary.rotation_deg.mean, 0.0, 1e-12);
}

TEST(FrameBaselines, ConstantVelocityCarriesRotation) {
  // A constant turn: every pair yaws 5 deg and moves 1 m along the body x axis.
  const SE3 turn(Eigen::AngleAxisd(5.0 / kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix(), Eigen::Vector3d(1, 0, 0));
  const SE3 faster(turn.rotation(), Eigen::Vector3d(1.2, 0, 0));
  const std::vector<std::optional<SE3>> truth = {turn, turn, faster};
  const FrameRelativeErrors e = scoreRelativeMotions(truth, constantVelocityPredictions(truth));
  ASSERT_EQ(e.summary.translation_m.count, 2u);
  EXPECT_NEAR(*e.translation_m[1], 0.0, 1e-12);
  EXPECT_NEAR(*e.translation_m[2], 0.2, 1e-12);
  EXPECT_NEAR(e.summary.rotation_deg.max, 0.0, 1e-9);
}

/// Constant body rate `w` [rad/s] sampled every `period_ns` over [0, end_ns].
std::vector<ImuSample> constantRate(const Eigen::Vector3d& w, TimestampNs period_ns, TimestampNs end_ns) {
  std::vector<ImuSample> imu;
  for (TimestampNs t = 0; t <= end_ns; t += period_ns) {
    ImuSample s;
    s.t_ns = t;
    s.gyro = w;
    s.accel = Eigen::Vector3d(0, 0, 9.81);
    imu.push_back(s);
  }
  return imu;
}

TEST(FrameBaselines, GyroIntegrationOfAConstantRateIsExp) {
  const Eigen::Vector3d w(0.4, -0.7, 1.1);  // [rad/s], |w| = 1.36 rad/s
  const std::vector<ImuSample> imu = constantRate(w, 5 * kMs, 2000 * kMs);  // 200 Hz for 2 s
  // 10 Hz frames offset from the samples by 12.3 ms, so every window starts and ends between samples.
  std::vector<TimestampNs> frames;
  for (int k = 0; k < 15; ++k) frames.push_back(12'300'000 + k * 100 * kMs);
  const auto predicted = gyroIntegrationPredictions(imu, frames);
  ASSERT_EQ(predicted.size(), frames.size() - 1);
  std::vector<std::optional<SE3>> truth;
  for (std::size_t k = 0; k + 1 < frames.size(); ++k) {
    const double dt = static_cast<double>(frames[k + 1] - frames[k]) * 1e-9;
    truth.emplace_back(SE3(so3::exp(w * dt), Eigen::Vector3d::Zero()));  // R_{B(k-1)B(k)} = Exp(w dt)
    ASSERT_TRUE(predicted[k].q_prev_curr) << k;
    EXPECT_FALSE(predicted[k].t_prev_curr);
  }
  const FrameRelativeErrors e = scoreRelativeMotions(truth, predicted, false, true);
  EXPECT_EQ(e.summary.rotation_deg.count, truth.size());
  EXPECT_LT(e.summary.rotation_deg.max, 1e-9);
  EXPECT_FALSE(e.summary.has_translation);
  // A sign error or a wrong frame (R^T instead of R) would be off by 2 |w| dt = 15.6 deg.
  const Eigen::Quaterniond wrong = so3::expQuat(-w * 0.1);
  EXPECT_GT(relativeRotationErrorDeg(truth[0]->rotation(), wrong), 15.0);
}

TEST(FrameBaselines, GyroIntegrationBridgesGapsAndSkipsUncoveredPairs) {
  const Eigen::Vector3d w(0.0, 0.0, 0.5);
  std::vector<ImuSample> imu = constantRate(w, 10 * kMs, 1000 * kMs);
  // A missing IMU window (250 ms, 450 ms): the rate on both sides is the same, so the
  // interpolation across the gap is still exact.
  std::vector<ImuSample> gapped;
  for (const ImuSample& s : imu) {
    if (s.t_ns <= 250 * kMs || s.t_ns >= 450 * kMs) gapped.push_back(s);
  }
  const std::vector<TimestampNs> frames = {-50 * kMs, 100 * kMs, 200 * kMs, 500 * kMs, 900 * kMs, 1100 * kMs};
  const auto predicted = gyroIntegrationPredictions(gapped, frames);
  ASSERT_EQ(predicted.size(), 5u);
  EXPECT_FALSE(predicted[0].q_prev_curr);  // starts before the first sample
  EXPECT_FALSE(predicted[4].q_prev_curr);  // ends after the last one
  for (int k : {1, 2, 3}) {
    ASSERT_TRUE(predicted[k].q_prev_curr) << k;
    const double dt = static_cast<double>(frames[k + 1] - frames[k]) * 1e-9;
    // Across the gap propagation takes one 200 ms RK4 step: its truncation error is ~5e-9 rad.
    EXPECT_NEAR(so3::angle(*predicted[k].q_prev_curr), 0.5 * dt, 2e-8) << k;
    EXPECT_NEAR(predicted[k].q_prev_curr->z() * predicted[k].q_prev_curr->w(), 0.5 * std::sin(0.5 * dt), 2e-8) << k;
  }
  EXPECT_TRUE(gyroIntegrationPredictions(gapped, {0}).empty());
}

}  // namespace
}  // namespace ssf::evaluation
