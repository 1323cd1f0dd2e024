// Health check and visual gating of the sliding-window estimator, on the feature-level
// simulation through the runner:
//  - a start with a 60 deg roll error (what a static initialization on a moving platform
//    gives) makes the state stop explaining the tracks: reported as a visual-inertial
//    divergence FailureEvent and re-initialized, ending far closer to the truth than with
//    the starvation check disabled;
//  - frames whose observations are rotated by 5 deg (spatial misalignment) lose their visual
//    factors by the per-frame chi-square test, and the trajectory error stays below the one
//    without gating;
//  - sliding (outlier) tracks are removed by the per-track chi-square test;
//  - the IMU-window gate does not fire on consistent (clean) data, also in hybrid mode where
//    the window median of the IMU factors' chi-square is tiny.
#include <cmath>
#include <iostream>
#include <memory>
#include <set>

#include <gtest/gtest.h>

#include "sliding_window_sim_run.h"

namespace ssf::optimizer {
namespace {

using test::FeatureSimOptions;
using test::FeatureSimulation;
using test::TrajectoryErrors;
using test::simOptions;

RunResult run(const FeatureSimulation& sim, SlidingWindowEstimator& estimator, const SE3& start_error = SE3()) {
  RunnerInput input = test::simulationRunnerInput(sim);
  const TimestampNs td_ns = sim.options().time_offset_ns;
  input.ground_truth_state = [&sim, td_ns, start_error](TimestampNs t_cam) {
    ImuState s = sim.trueState(t_cam + td_ns);
    s.q_W_B = start_error.rotation() * s.q_W_B;
    return std::optional<ImuState>(s);
  };
  RunnerOptions runner_options;
  runner_options.initialize_from_ground_truth = true;
  return runEstimator(estimator, input, runner_options);
}

TEST(SlidingWindowHealth, TiltedStartIsReportedAsDivergenceAndReinitialized) {
  const FeatureSimulation sim(simOptions(31, 10.0));
  const SE3 tilt(Eigen::Quaterniond(Eigen::AngleAxisd(60.0 * M_PI / 180.0, Eigen::Vector3d::UnitX())),
                 Eigen::Vector3d::Zero());
  SlidingWindowEstimator checked(test::slidingWindowSimulationOptions(sim, SlidingWindowMode::kClassical), nullptr,
                                 test::simulatedFrontend(sim));
  const RunResult checked_result = run(sim, checked, tilt);
  SlidingWindowOptions unchecked_options = test::slidingWindowSimulationOptions(sim, SlidingWindowMode::kClassical);
  unchecked_options.failure.max_starved_frames = 1000000;
  unchecked_options.failure.max_speed_mps = 1e6;
  unchecked_options.failure.max_position_jump_m = 1e6;
  unchecked_options.failure.max_mean_chi2 = 1e12;
  SlidingWindowEstimator unchecked(unchecked_options, nullptr, test::simulatedFrontend(sim));
  const RunResult unchecked_result = run(sim, unchecked, tilt);
  const TrajectoryErrors e_checked = test::trajectoryErrors(sim, checked_result.trajectory);
  const TrajectoryErrors e_unchecked = test::trajectoryErrors(sim, unchecked_result.trajectory);
  std::cout << "tilted start: checked rmse " << e_checked.position_rmse_m << " m, final " << e_checked.final_position_error_m
            << " m, failures " << checked_result.diagnostics.failures.size() << "; unchecked rmse "
            << e_unchecked.position_rmse_m << " m, final " << e_unchecked.final_position_error_m << " m, failures "
            << unchecked_result.diagnostics.failures.size() << "\n";
  for (const auto& f : checked_result.diagnostics.failures) std::cout << "  " << nsToSeconds(f.t_ns) << " s: " << f.reason << "\n";
  ASSERT_TRUE(e_checked.finite);
  ASSERT_GE(checked_result.diagnostics.failures.size(), 1u);
  EXPECT_FALSE(checked_result.diagnostics.failures.front().reason.empty());
  EXPECT_EQ(checked_result.trajectory.size(), sim.frames().size());
  EXPECT_LT(e_checked.final_position_error_m, 0.5 * e_unchecked.final_position_error_m);
}

TEST(SlidingWindowHealth, MisalignedFramesLoseTheirVisualFactors) {
  const FeatureSimulation sim(simOptions(32, 12.0));
  // Every 20th frame's bearings rotated by 5 deg about the optical axis and 3 deg about x.
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(5.0 * M_PI / 180.0, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(3.0 * M_PI / 180.0, Eigen::Vector3d::UnitX())).toRotationMatrix();
  FeatureFrontend misaligned = [&sim, R](const FrameInput& frame) {
    FrameObservations observations = sim.frames()[frame.index].observations;
    if (frame.index % 20 == 10) {
      for (FeatureObservation& obs : observations) {
        const Eigen::Vector3d b = R * Eigen::Vector3d(obs.xy.x(), obs.xy.y(), 1.0);
        obs.xy = b.head<2>() / b.z();
      }
    }
    return observations;
  };
  SlidingWindowEstimator gated(test::slidingWindowSimulationOptions(sim, SlidingWindowMode::kClassical), nullptr, misaligned);
  const RunResult gated_result = run(sim, gated);
  SlidingWindowOptions ungated_options = test::slidingWindowSimulationOptions(sim, SlidingWindowMode::kClassical);
  ungated_options.visual.chi2_gating = false;
  SlidingWindowEstimator ungated(ungated_options, nullptr, misaligned);
  const RunResult ungated_result = run(sim, ungated);
  const TrajectoryErrors e_gated = test::trajectoryErrors(sim, gated_result.trajectory);
  const TrajectoryErrors e_ungated = test::trajectoryErrors(sim, ungated_result.trajectory);
  const double frames_dropped = gated_result.diagnostics.counters.at("gated_frames");
  std::cout << "misaligned frames: gated rmse " << e_gated.position_rmse_m << " m (" << frames_dropped
            << " frames dropped), ungated rmse " << e_ungated.position_rmse_m << " m\n";
  ASSERT_TRUE(e_gated.finite);
  const double misaligned_frames = std::floor((static_cast<double>(sim.frames().size()) - 10.0) / 20.0) + 1.0;
  EXPECT_GE(frames_dropped, misaligned_frames - 1.0);
  EXPECT_LE(frames_dropped, misaligned_frames + 3.0);   // clean frames are (nearly) never dropped
  EXPECT_LT(e_gated.position_rmse_m, e_ungated.position_rmse_m);
  EXPECT_TRUE(gated_result.diagnostics.failures.empty());
}

TEST(SlidingWindowHealth, SlidingTracksAreGatedOut) {
  FeatureSimOptions sim_options = simOptions(33, 12.0);
  sim_options.outlier_fraction = 0.15;
  const FeatureSimulation sim(sim_options);
  SlidingWindowEstimator gated(test::slidingWindowSimulationOptions(sim, SlidingWindowMode::kClassical), nullptr,
                               test::simulatedFrontend(sim));
  const RunResult result = run(sim, gated);
  const TrajectoryErrors e = test::trajectoryErrors(sim, result.trajectory);
  std::cout << "sliding tracks: rmse " << e.position_rmse_m << " m, gated tracks "
            << result.diagnostics.counters.at("gated_tracks") << "\n";
  ASSERT_TRUE(e.finite);
  EXPECT_GT(result.diagnostics.counters.at("gated_tracks"), 10.0);
  EXPECT_LT(e.final_position_error_m, 0.02 * FeatureSimulation::distance(0.0, 12.0));
  EXPECT_TRUE(result.diagnostics.failures.empty());
}

// The IMU-window gate (imu_gate_ratio) must not fire on consistent data: on the clean
// simulation no IMU factor is down-weighted and the trajectory equals the ungated one.
TEST(SlidingWindowHealth, ImuGateLeavesConsistentWindowsAlone) {
  const FeatureSimulation sim(simOptions(34, 8.0));
  SlidingWindowEstimator gated(test::slidingWindowSimulationOptions(sim, SlidingWindowMode::kClassical), nullptr,
                               test::simulatedFrontend(sim));
  const RunResult gated_result = run(sim, gated);
  SlidingWindowOptions ungated_options = test::slidingWindowSimulationOptions(sim, SlidingWindowMode::kClassical);
  ungated_options.imu_gate_ratio = 0.0;
  SlidingWindowEstimator ungated(ungated_options, nullptr, test::simulatedFrontend(sim));
  const RunResult ungated_result = run(sim, ungated);
  EXPECT_EQ(gated_result.diagnostics.counters.at("gated_imu_windows"), 0.0);
  EXPECT_NEAR(test::trajectoryErrors(sim, gated_result.trajectory).position_rmse_m,
              test::trajectoryErrors(sim, ungated_result.trajectory).position_rmse_m, 1e-9);
}

// Hybrid mode with a weakly weighted learned factor: each frame's state is then set almost
// entirely by its own IMU factor, so the IMU factors' chi-square after the solve is ~0 and
// 50x their median is no test of consistency. The chi-square(15) quantile keeps the gate shut;
// the ratio alone gates clean windows.
TEST(SlidingWindowHealth, ImuGateNeedsTheChiSquareQuantileInHybridMode) {
  const FeatureSimulation sim(simOptions(35, 8.0));
  auto gated_windows = [&](double confidence) {
    SlidingWindowOptions options = test::slidingWindowSimulationOptions(sim, SlidingWindowMode::kHybrid);
    options.learned.translation_correlation_frames = 100.0;
    options.learned.translation_bias_correlation_frames = 0.0;   // c instead of the bias state
    options.imu_gate_confidence = confidence;
    auto source = std::make_shared<test::GroundTruthReplaySource>(sim, test::replayVariance(), 7);
    SlidingWindowEstimator estimator(options, source);
    return run(sim, estimator).diagnostics.counters.at("gated_imu_windows");
  };
  const double ratio_only = gated_windows(0.0);
  const double with_quantile = gated_windows(0.9999);
  std::cout << "clean hybrid run: gated IMU windows " << ratio_only << " (ratio alone), " << with_quantile
            << " (ratio and chi-square quantile)\n";
  EXPECT_GT(ratio_only, 0.0);
  EXPECT_EQ(with_quantile, 0.0);
}

}  // namespace
}  // namespace ssf::optimizer
