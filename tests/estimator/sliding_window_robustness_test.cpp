// The sliding-window estimator under missing inputs and divergence, on the feature-level
// simulation through the runner (started from ground truth):
//  - missing frames (a 1 s outage and single ones) and a 0.3 s hole in the IMU stream
//    finish finite with a pose for every frame, in all three modes;
//  - an injected divergence is reported as a FailureEvent and recovered from, and with
//    the default plausibility limit the same spike is dropped and bridged.
#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "sliding_window_sim_run.h"

namespace ssf::optimizer {
namespace {

using test::FeatureSimOptions;
using test::FeatureSimulation;
using test::TrajectoryErrors;
using test::simOptions;
using test::replayVariance;

TEST(SlidingWindowEstimator, MissingFramesAndImuHoleFinishFinite) {
  FeatureSimOptions sim_options = simOptions(23, 15.0);
  for (int f = 50; f < 70; ++f) sim_options.missing_frames.push_back(f);
  for (int f : {100, 150, 151, 200, 250}) sim_options.missing_frames.push_back(f);
  sim_options.imu_gap_start_s = 8.0;
  sim_options.imu_gap_end_s = 8.3;
  const FeatureSimulation sim(sim_options);
  const double distance = FeatureSimulation::distance(0.0, 15.0);
  for (SlidingWindowMode mode : {SlidingWindowMode::kClassical, SlidingWindowMode::kHybrid, SlidingWindowMode::kFull}) {
    auto source = std::make_shared<test::GroundTruthReplaySource>(sim, replayVariance(), 9);
    SlidingWindowEstimator estimator(test::slidingWindowSimulationOptions(sim, mode), source,
                                     test::simulatedFrontend(sim));
    const RunResult result = test::runFromGroundTruth(sim, estimator);
    const TrajectoryErrors e = test::trajectoryErrors(sim, result.trajectory);
    SCOPED_TRACE(toString(mode));
    ASSERT_TRUE(e.finite);
    EXPECT_EQ(result.trajectory.size(), sim.frames().size());   // a pose for every frame, missing or not
    EXPECT_EQ(result.diagnostics.frames_missing, 25u);
    EXPECT_GE(result.diagnostics.counters.at("imu_gaps_bridged"), 5.0);   // 0.3 s = 6 frame intervals
    EXPECT_TRUE(result.diagnostics.failures.empty());
    std::cout << toString(mode) << " with holes: rmse " << e.position_rmse_m << " m, final " << e.final_position_error_m
              << " m\n";
    EXPECT_LT(e.final_position_error_m, 0.05 * distance);
    const std::optional<ImuState> state = estimator.currentState();
    ASSERT_TRUE(state);
    EXPECT_TRUE(state->v_W.allFinite() && state->gyro_bias.allFinite() && state->accel_bias.allFinite());
  }
}

// A 3e4 m/s^2 accelerometer spike (150 m/s in one 5 ms sample), let through by raising the
// plausibility limit: the speed check reports it, the window restarts from the last good
// state and keeps tracking.
TEST(SlidingWindowEstimator, InjectedDivergenceIsReportedAndRecovered) {
  FeatureSimOptions sim_options = simOptions(24, 12.0);
  sim_options.imu_spike_at_s = 6.0;
  sim_options.imu_spike_accel = Eigen::Vector3d(3e4, -2e4, 1e4);
  const FeatureSimulation sim(sim_options);
  SlidingWindowOptions options = test::slidingWindowSimulationOptions(sim, SlidingWindowMode::kClassical);
  options.failure.max_imu_accel_mps2 = 1e9;
  SlidingWindowEstimator estimator(options, nullptr, test::simulatedFrontend(sim));
  const RunResult result = test::runFromGroundTruth(sim, estimator);
  const TrajectoryErrors e = test::trajectoryErrors(sim, result.trajectory);
  ASSERT_TRUE(e.finite);
  ASSERT_GE(result.diagnostics.failures.size(), 1u);
  EXPECT_LE(result.diagnostics.failures.size(), 3u);
  EXPECT_GE(result.diagnostics.failures.front().t_ns, secondsToNs(6.0));
  EXPECT_LE(result.diagnostics.failures.front().t_ns, secondsToNs(6.2));
  EXPECT_FALSE(result.diagnostics.failures.front().reason.empty());
  EXPECT_EQ(result.trajectory.size(), sim.frames().size());
  EXPECT_LT(e.final_position_error_m, 0.05 * FeatureSimulation::distance(0.0, 12.0));

  // With the default limit the spike is dropped as implausible and bridged: no failure at all.
  // Track/frame chi-square gating is off here: this case checks the spike guard alone.
  // With gating on it ends at 0.216 m (1.5 %) instead of 0.123 m, but not because of the
  // spike: the same simulation without any spike also ends at 0.216 m with gating and
  // 0.123 m without; no IMU window is gated, 473 tracks are, and this simulation has no
  // outlier tracks. The track gate (each track re-tested at every solve at 0.999) discards
  // inliers here: a property of the visual gating, measured, not yet tuned.
  SlidingWindowOptions guarded_options = test::slidingWindowSimulationOptions(sim, SlidingWindowMode::kClassical);
  guarded_options.visual.chi2_gating = false;
  SlidingWindowEstimator guarded(guarded_options, nullptr, test::simulatedFrontend(sim));
  const RunResult guarded_result = test::runFromGroundTruth(sim, guarded);
  EXPECT_TRUE(guarded_result.diagnostics.failures.empty());
  EXPECT_EQ(guarded_result.diagnostics.counters.at("imu_samples_dropped"), 1.0);
  EXPECT_LT(test::trajectoryErrors(sim, guarded_result.trajectory).final_position_error_m,
            0.01 * FeatureSimulation::distance(0.0, 12.0));
}

}  // namespace
}  // namespace ssf::optimizer
