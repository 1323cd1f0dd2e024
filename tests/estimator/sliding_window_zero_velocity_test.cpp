// Zero-velocity factors in the sliding window (sliding_window_zero_velocity.cpp): a still
// platform held at rest, the gyro bias measured at rest, a still camera not mistaken for
// a visual-inertial divergence, and a moving run on which the detector never fires.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "sliding_window_sim_run.h"
#include "still_sequence.h"
#include "ssf/estimator/optimizer/sliding_window_estimator.h"

namespace ssf {
namespace {

using optimizer::SlidingWindowEstimator;
using optimizer::SlidingWindowMode;
using optimizer::SlidingWindowOptions;

constexpr double kFocalPx = 460.0;

SlidingWindowOptions stillOptions(const ZeroVelocityOptions& zero_velocity) {
  SlidingWindowOptions options;
  options.mode = SlidingWindowMode::kClassical;
  options.visual.focal_length_px = kFocalPx;
  options.visual.pixel_noise_px = 0.3;
  options.solver.max_solver_time_s = 10.0;   // iteration-bounded: reproducible under load
  options.zero_velocity = zero_velocity;
  return options;
}

struct StillRun {
  double max_position_change_m = 0.0;
  double final_speed_mps = 0.0;
  double gyro_bias_error = 0.0;   ///< [rad/s]
  double zero_velocity_frames = 0.0;
  std::size_t poses = 0;
  std::size_t failures = 0;
};

StillRun runStill(const ZeroVelocityOptions& zero_velocity, double duration_s = 10.0) {
  const SlidingWindowOptions options = stillOptions(zero_velocity);
  const test::StillSequence seq = test::makeStillSequence(duration_s, options.imu_noise, 0.3, kFocalPx);
  SlidingWindowEstimator estimator(options, nullptr,
                                   [&seq](const FrameInput& frame) { return seq.frames[frame.index].second; });
  estimator.initializeFromState(seq.truth);   // biases unknown (zero), within the initial std
  static const std::uint8_t pixel = 0;
  Image image;
  image.width = image.height = 1;
  image.stride = 1;
  image.data = &pixel;
  StillRun run;
  std::size_t next = 0;
  for (std::size_t f = 0; f < seq.frames.size(); ++f) {
    const TimestampNs t_ns = seq.frames[f].first;
    while (next < seq.imu.size() && seq.imu[next].t_ns <= t_ns + 10'000'000) estimator.feedImu(seq.imu[next++]);
    estimator.feedFrame({t_ns, f, image});
  }
  for (const StampedPose& pose : estimator.trajectory()) {
    run.max_position_change_m = std::max(run.max_position_change_m, (pose.T_W_B.translation() - seq.truth.p_W_B).norm());
  }
  const ImuState last = *estimator.currentState();
  run.final_speed_mps = last.v_W.norm();
  run.gyro_bias_error = (last.gyro_bias - seq.gyro_bias).norm();
  const EstimatorDiagnostics d = estimator.diagnostics();
  run.zero_velocity_frames = d.counters.count("zero_velocity_frames") ? d.counters.at("zero_velocity_frames") : 0.0;
  run.poses = estimator.trajectory().size();
  run.failures = d.failures.size();
  return run;
}

ZeroVelocityOptions sensorNoiseZupt() {
  ZeroVelocityOptions z;   // the sensor's own noise: the simulated IMU does not vibrate
  z.enabled = true;
  return z;
}

TEST(SlidingWindowZeroVelocity, HoldsAStillPlatformAtRest) {
  const StillRun on = runStill(sensorNoiseZupt());
  ZeroVelocityOptions disabled;
  disabled.enabled = false;
  const StillRun off = runStill(disabled);
  ASSERT_GT(on.poses, 190u);
  EXPECT_GT(on.zero_velocity_frames, 0.9 * static_cast<double>(on.poses));
  EXPECT_LT(on.max_position_change_m, 1e-3);
  EXPECT_LT(on.final_speed_mps, 1e-3);
  EXPECT_EQ(on.failures, 0u);
  // Without the factors a still camera gives no parallax and the window drifts on the IMU.
  EXPECT_GT(off.max_position_change_m, 10.0 * on.max_position_change_m);
  std::printf("still 10 s: max position change ZUPT on %.6f m, off %.4f m; final speed on %.2g, off %.2g m/s\n",
              on.max_position_change_m, off.max_position_change_m, on.final_speed_mps, off.final_speed_mps);
}

TEST(SlidingWindowZeroVelocity, TheDefaultHoldsTheStart) {
  const StillRun run = runStill(SlidingWindowOptions{}.zero_velocity);
  EXPECT_GT(run.zero_velocity_frames, 0.9 * static_cast<double>(run.poses));
  EXPECT_LT(run.max_position_change_m, 1e-2);
  EXPECT_EQ(run.failures, 0u);
}

TEST(SlidingWindowZeroVelocity, GyroReadingsMeasureTheBiasAtRest) {
  ZeroVelocityOptions z = sensorNoiseZupt();
  z.update_gyro_bias = true;
  const StillRun with_bias = runStill(z);
  const StillRun without = runStill(sensorNoiseZupt());
  EXPECT_LT(with_bias.max_position_change_m, 1e-3);
  EXPECT_LT(with_bias.gyro_bias_error, 2e-4);   // from 2.7e-3 at the start
  EXPECT_LT(with_bias.gyro_bias_error, without.gyro_bias_error);
}

TEST(SlidingWindowZeroVelocity, AStillCameraIsNotAVisualDivergence) {
  // No ZUPT: every track lacks parallax, so none triangulates; that is not starvation.
  ZeroVelocityOptions disabled;
  disabled.enabled = false;
  const StillRun run = runStill(disabled, 4.0);
  EXPECT_EQ(run.failures, 0u);
  EXPECT_GT(run.poses, 70u);
}

TEST(SlidingWindowZeroVelocity, NeverFiresOnAMovingPlatform) {
  const test::FeatureSimulation sim(test::simOptions(3, 12.0));
  SlidingWindowOptions options = test::slidingWindowSimulationOptions(sim, SlidingWindowMode::kClassical);
  options.zero_velocity.enabled = false;
  SlidingWindowEstimator plain(options, nullptr, test::simulatedFrontend(sim));
  test::runFromGroundTruth(sim, plain);
  options.zero_velocity = SlidingWindowOptions{}.zero_velocity;   // the default: at the start only
  SlidingWindowEstimator with_zupt(options, nullptr, test::simulatedFrontend(sim));
  test::runFromGroundTruth(sim, with_zupt);
  EXPECT_EQ(with_zupt.diagnostics().counters.at("zero_velocity_frames"), 0.0);
  ASSERT_EQ(with_zupt.trajectory().size(), plain.trajectory().size());
  EXPECT_EQ(with_zupt.trajectory().back().T_W_B.translation(), plain.trajectory().back().T_W_B.translation());
}

}  // namespace
}  // namespace ssf
