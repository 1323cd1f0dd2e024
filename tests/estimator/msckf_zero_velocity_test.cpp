// Zero-velocity detection and update in the MSCKF (zero_velocity_detector.h).
#include <gtest/gtest.h>

#include <vector>

#include "msckf_sim_run.h"
#include "still_sequence.h"
#include "ssf/estimator/msckf_filter.h"
#include "ssf/estimator/zero_velocity_detector.h"

namespace ssf {
namespace {

struct StillRun {
  double max_position_change_m = 0.0;
  double final_velocity_var = 0.0;   ///< trace of the velocity covariance [m^2/s^2]
  double initial_velocity_var = 0.0;
  std::size_t zero_velocity_frames = 0;
  std::size_t frames = 0;
  double gyro_bias_error = 0.0;      ///< [rad/s]
};

StillRun runStill(bool zupt, bool gyro_bias_update = false) {
  MsckfOptions options;
  options.zero_velocity = ZeroVelocityOptions{};   // the sensor's noise: this IMU does not vibrate
  options.zero_velocity.enabled = zupt;
  options.zero_velocity.update_gyro_bias = gyro_bias_update;
  const test::StillSequence seq = test::makeStillSequence(10.0, options.imu_noise, 0.3, options.focal_length_px);
  MsckfFilter filter(options);
  filter.initialize(seq.truth);  // biases unknown (zero), within the initial std
  StillRun run;
  run.initial_velocity_var = filter.state().P.block<3, 3>(ImuErrorIndex::kVelocity, ImuErrorIndex::kVelocity).trace();
  std::size_t next = 0;
  for (const auto& [t_ns, obs] : seq.frames) {
    while (next < seq.imu.size() && seq.imu[next].t_ns <= t_ns + 10'000'000) filter.feedImu(seq.imu[next++]);
    if (!filter.feedFrame(t_ns, obs).processed) continue;
    ++run.frames;
    run.max_position_change_m = std::max(run.max_position_change_m, (filter.state().imu.p_W_B - seq.truth.p_W_B).norm());
  }
  run.final_velocity_var = filter.state().P.block<3, 3>(ImuErrorIndex::kVelocity, ImuErrorIndex::kVelocity).trace();
  run.zero_velocity_frames = filter.zeroVelocityFrames();
  run.gyro_bias_error = (filter.state().imu.gyro_bias - Eigen::Vector3d(0.002, -0.001, 0.0015)).norm();
  return run;
}

TEST(MsckfZeroVelocity, HoldsAStillPlatformAtRest) {
  const StillRun on = runStill(true);
  const StillRun off = runStill(false);
  ASSERT_GT(on.frames, 190u);
  EXPECT_GT(on.zero_velocity_frames, on.frames * 9 / 10);
  EXPECT_LT(on.max_position_change_m, 1e-3);
  EXPECT_LT(on.final_velocity_var, 1e-2 * on.initial_velocity_var);
  // Without ZUPT a static camera gives no parallax and the IMU drifts.
  EXPECT_EQ(off.zero_velocity_frames, 0u);
  EXPECT_GT(off.max_position_change_m, 10.0 * on.max_position_change_m);
  EXPECT_GT(off.final_velocity_var, on.final_velocity_var * 100.0);
  std::printf("still 10 s: max position change ZUPT on %.6f m, off %.4f m; velocity var on %.3g, off %.3g (initial %.3g)\n",
              on.max_position_change_m, off.max_position_change_m, on.final_velocity_var, off.final_velocity_var,
              on.initial_velocity_var);
}

TEST(MsckfZeroVelocity, GyroReadingsMeasureTheBiasAtRest) {
  const StillRun run = runStill(true, true);
  EXPECT_LT(run.max_position_change_m, 1e-3);
  EXPECT_LT(run.gyro_bias_error, 2e-4);  // from 2.7e-3 at the start
}

TEST(MsckfZeroVelocity, ImageVoteRejectsConstantVelocity) {
  // Rest-like IMU readings (constant velocity, no rotation), but the features move 3 px a frame.
  ZeroVelocityOptions options;
  options.enabled = true;
  const ImuNoise noise;
  ImuState state;
  state.v_W = Eigen::Vector3d(0.3, 0.0, 0.0);
  std::vector<ImuSample> samples;
  for (int k = 1; k <= 10; ++k) samples.push_back({secondsToNs(k * 0.005), Eigen::Vector3d::Zero(), -kGravityW});
  auto frame = [](double shift) {
    FrameObservations obs;
    for (std::uint64_t i = 0; i < 30; ++i) obs.push_back({i, Eigen::Vector2d(0.01 * i + shift, -0.005 * i)});
    return obs;
  };
  ZeroVelocityDetector detector(options);
  const double f = 460.0;
  EXPECT_FALSE(detector.detect(samples, state, noise, Eigen::Vector3d::Zero(), frame(0.0), f));  // no reference yet
  EXPECT_TRUE(detector.lastImuTest().passed);
  EXPECT_FALSE(detector.detect(samples, state, noise, Eigen::Vector3d::Zero(), frame(3.0 / f), f));
  EXPECT_NEAR(detector.lastDisparity().median_px, 3.0, 1e-9);
  // The same IMU with a still image is still, and the reference stays while still.
  EXPECT_TRUE(detector.detect(samples, state, noise, Eigen::Vector3d::Zero(), frame(3.2 / f), f));
  EXPECT_TRUE(detector.detect(samples, state, noise, Eigen::Vector3d::Zero(), frame(3.9 / f), f));
  EXPECT_FALSE(detector.detect(samples, state, noise, Eigen::Vector3d::Zero(), frame(4.1 / f), f));  // 1.1 px drift
}

TEST(MsckfZeroVelocity, OnlyAtStartEndsWithTheFirstMotion) {
  ZeroVelocityOptions options;
  options.enabled = true;
  options.only_at_start = true;
  const ImuNoise noise;
  const ImuState state;
  std::vector<ImuSample> samples;
  for (int k = 1; k <= 10; ++k) samples.push_back({secondsToNs(k * 0.005), Eigen::Vector3d::Zero(), -kGravityW});
  auto frame = [](double shift) {
    FrameObservations obs;
    for (std::uint64_t i = 0; i < 30; ++i) obs.push_back({i, Eigen::Vector2d(0.01 * i + shift, 0.0)});
    return obs;
  };
  ZeroVelocityDetector detector(options);
  const Eigen::Vector3d var = Eigen::Vector3d::Zero();
  EXPECT_FALSE(detector.detect(samples, state, noise, var, frame(0.0), 460.0));  // the first frame: no reference
  EXPECT_TRUE(detector.detect(samples, state, noise, var, frame(0.0), 460.0));
  EXPECT_FALSE(detector.detect(samples, state, noise, var, frame(0.05), 460.0));  // moving
  EXPECT_FALSE(detector.detect(samples, state, noise, var, frame(0.05), 460.0));  // still again, but not the start
  detector.reset();
  EXPECT_FALSE(detector.detect(samples, state, noise, var, frame(0.05), 460.0));
  EXPECT_TRUE(detector.detect(samples, state, noise, var, frame(0.05), 460.0));
}

TEST(MsckfZeroVelocity, ImuVoteRejectsRotationAndAcceleration) {
  ZeroVelocityOptions options;
  const ImuNoise noise;
  const ImuState state;
  std::vector<ImuSample> rest, turning, accelerating;
  for (int k = 1; k <= 10; ++k) {
    rest.push_back({secondsToNs(k * 0.005), Eigen::Vector3d::Zero(), -kGravityW});
    turning.push_back({rest.back().t_ns, Eigen::Vector3d(0.0, 0.0, 0.05), -kGravityW});
    accelerating.push_back({rest.back().t_ns, Eigen::Vector3d::Zero(), -kGravityW + Eigen::Vector3d(0.3, 0.0, 0.0)});
  }
  EXPECT_TRUE(imuStillnessTest(rest, state, noise, Eigen::Vector3d::Zero(), options).passed);
  EXPECT_FALSE(imuStillnessTest(turning, state, noise, Eigen::Vector3d::Zero(), options).passed);
  EXPECT_FALSE(imuStillnessTest(accelerating, state, noise, Eigen::Vector3d::Zero(), options).passed);
}

TEST(MsckfZeroVelocity, NeverFiresOnAMovingPlatform) {
  test::FeatureSimOptions sim_options;
  sim_options.duration_s = 20.0;
  const test::FeatureSimulation sim(sim_options);
  MsckfOptions options = test::simulationFilterOptions(sim);
  options.zero_velocity.enabled = false;
  const test::SimRunResult plain = test::runMsckfOnSimulation(sim, options, 3);
  options.zero_velocity = ZeroVelocityOptions{};
  options.zero_velocity.enabled = true;
  MsckfFilter filter(options);
  const test::SimRunResult with_zupt = test::runMsckfOnSimulation(sim, options, 3, &filter);
  EXPECT_EQ(filter.zeroVelocityFrames(), 0u);
  EXPECT_EQ(with_zupt.final_state.imu.p_W_B, plain.final_state.imu.p_W_B);
  EXPECT_EQ(with_zupt.final_position_error_m, plain.final_position_error_m);
}

}  // namespace
}  // namespace ssf
