// The MSCKF end to end on the feature-level simulation (feature_simulation.h):
// drift and NEES consistency (with and without FEJ), chi-square gating of outlier
// tracks, missing frames, IMU gaps, an injected divergence and online calibration.
// Short versions of the figures; the 20-run Monte-Carlo lives in bench/msckf_bench.
#include <cmath>

#include <gtest/gtest.h>

#include "msckf_sim_run.h"
#include "ssf/core/chi_square.h"
#include "ssf/estimator/msckf_estimator.h"
#include "ssf/estimator/runner.h"

namespace ssf {
namespace {

using test::FeatureSimOptions;
using test::FeatureSimulation;
using test::runMsckfOnSimulation;
using test::SimRunResult;

FeatureSimOptions shortRun(std::uint64_t seed, double duration_s = 30.0) {
  FeatureSimOptions options;
  options.duration_s = duration_s;
  options.seed = seed;
  return options;
}

// Average over runs of the per-frame NEES, then over time; compared with the band of
// the mean of `runs` chi-square(6) variables: [chi2_{6 runs}(0.025), chi2_{6 runs}(0.975)] / runs.
void expectConsistentAndAccurate(bool fej) {
  constexpr int kRuns = 3;
  double nees_sum = 0.0;
  for (int run = 0; run < kRuns; ++run) {
    const FeatureSimulation sim(shortRun(100 + run));
    MsckfOptions options = test::simulationFilterOptions(sim);
    options.first_estimate_jacobians = fej;
    const SimRunResult result = runMsckfOnSimulation(sim, options, 500 + run);
    ASSERT_TRUE(result.finite);
    EXPECT_EQ(result.failures, 0u);
    EXPECT_GT(result.features_used, 5000);
    // Drift: at most 1 % of the distance travelled (about 38 m in 30 s).
    EXPECT_LT(result.final_position_error_m, 0.01 * result.distance_m) << "run " << run;
    nees_sum += result.meanNees();
  }
  const double mean_nees = nees_sum / kRuns;
  const double low = chiSquareQuantile(0.025, 6 * kRuns) / kRuns;
  const double high = chiSquareQuantile(0.975, 6 * kRuns) / kRuns;
  EXPECT_GT(mean_nees, low) << "band [" << low << ", " << high << "]";
  EXPECT_LT(mean_nees, high) << "band [" << low << ", " << high << "]";
}

TEST(MsckfSimulation, DriftAndPoseNeesWithFej) { expectConsistentAndAccurate(true); }
TEST(MsckfSimulation, DriftAndPoseNeesWithoutFej) { expectConsistentAndAccurate(false); }

// 10 % of the tracks slide away from their landmark (a KLT failure mode). The gate
// rejects them; without the gate the same run is clearly worse.
TEST(MsckfSimulation, ChiSquareGateRejectsOutlierTracks) {
  FeatureSimOptions sim_options = shortRun(7, 20.0);
  sim_options.outlier_fraction = 0.1;
  const FeatureSimulation sim(sim_options);
  const MsckfOptions gated = test::simulationFilterOptions(sim);
  MsckfOptions ungated = gated;
  ungated.chi2_gating = false;
  const SimRunResult with_gate = runMsckfOnSimulation(sim, gated, 1);
  const SimRunResult without_gate = runMsckfOnSimulation(sim, ungated, 1);
  ASSERT_TRUE(with_gate.finite);
  EXPECT_LT(with_gate.final_position_error_m, 0.01 * with_gate.distance_m);
  // About 10 % outliers plus the gate's 5 % false alarms among the inliers.
  const double rejected_share = static_cast<double>(with_gate.features_rejected) /
                                static_cast<double>(with_gate.features_used + with_gate.features_rejected);
  EXPECT_GT(rejected_share, 0.08);
  EXPECT_LT(rejected_share, 0.25);
  EXPECT_EQ(without_gate.features_rejected, 0);
  EXPECT_GT(without_gate.final_position_error_m, 3.0 * with_gate.final_position_error_m);
}

// Missing images (single ones and a 1 s outage): the filter propagates through them,
// does not clone, and comes back without a failure.
TEST(MsckfSimulation, MissingFramesFinishFiniteWithoutFailure) {
  FeatureSimOptions sim_options = shortRun(8, 20.0);
  for (int f = 50; f < 70; ++f) sim_options.missing_frames.push_back(f);
  for (int f : {100, 150, 151, 200, 260, 300}) sim_options.missing_frames.push_back(f);
  const FeatureSimulation sim(sim_options);
  const SimRunResult result = runMsckfOnSimulation(sim, test::simulationFilterOptions(sim), 2);
  ASSERT_TRUE(result.finite);
  EXPECT_EQ(result.failures, 0u);
  EXPECT_EQ(result.pose_nees.size(), sim.frames().size());  // a pose for every frame, missing or not
  EXPECT_LT(result.final_position_error_m, 0.02 * result.distance_m);
}

// A 0.3 s hole in the IMU stream: integrated across with interpolated readings,
// the covariance grows accordingly and the run finishes finite.
TEST(MsckfSimulation, ImuGapFinishesFinite) {
  FeatureSimOptions sim_options = shortRun(9, 20.0);
  sim_options.imu_gap_start_s = 8.0;
  sim_options.imu_gap_end_s = 8.3;
  const FeatureSimulation sim(sim_options);
  const SimRunResult result = runMsckfOnSimulation(sim, test::simulationFilterOptions(sim), 3);
  ASSERT_TRUE(result.finite);
  EXPECT_LT(result.final_position_error_m, 0.05 * result.distance_m);
  for (double nees : result.pose_nees) ASSERT_TRUE(std::isfinite(nees));
}

// A huge accelerometer spike makes the velocity explode: detected, reported with
// its time, and the filter re-initializes and keeps tracking.
TEST(MsckfSimulation, InjectedDivergenceIsDetectedAndRecovered) {
  FeatureSimOptions sim_options = shortRun(10, 20.0);
  sim_options.imu_spike_at_s = 6.0;
  sim_options.imu_spike_accel = Eigen::Vector3d(3e4, -2e4, 1e4);
  const FeatureSimulation sim(sim_options);
  MsckfFilter filter(test::simulationFilterOptions(sim));
  const SimRunResult result = runMsckfOnSimulation(sim, filter.options(), 4, &filter);
  ASSERT_TRUE(result.finite);
  ASSERT_GE(filter.failures().size(), 1u);
  EXPECT_LE(filter.failures().size(), 2u);
  EXPECT_GE(filter.failures().front().t_ns, secondsToNs(6.0));
  EXPECT_LE(filter.failures().front().t_ns, secondsToNs(6.1));
  EXPECT_FALSE(filter.failures().front().reason.empty());
  EXPECT_LT(result.final_position_error_m, 0.05 * result.distance_m);
  EXPECT_GT(result.features_used, 2000);
}

// Non-finite IMU samples are dropped, never integrated.
TEST(MsckfFilter, DropsNonFiniteAndOutOfOrderImuSamples) {
  MsckfFilter filter;
  filter.initialize(ImuState{});
  filter.feedImu({0, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 9.81)});
  filter.feedImu({5'000'000, Eigen::Vector3d::Constant(NAN), Eigen::Vector3d(0, 0, 9.81)});
  filter.feedImu({0, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 9.81)});
  filter.feedImu({10'000'000, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 9.81)});
  EXPECT_EQ(filter.droppedImuSamples(), 2u);
  const MsckfFrameReport report = filter.feedFrame(10'000'000, {});
  EXPECT_TRUE(report.processed);
  EXPECT_TRUE(filter.state().imu.p_W_B.allFinite());
  EXPECT_LT(filter.state().imu.p_W_B.norm(), 1e-9);
  // A frame the IMU has not reached yet is not processed.
  EXPECT_FALSE(filter.feedFrame(50'000'000, {}).processed);
}

// Online time-offset calibration: frames stamped 8 ms early are recovered.
TEST(MsckfSimulation, EstimatesTimeOffsetOnline) {
  FeatureSimOptions sim_options = shortRun(11, 20.0);
  sim_options.time_offset_ns = 8'000'000;
  const FeatureSimulation sim(sim_options);
  MsckfOptions options = test::simulationFilterOptions(sim);
  options.estimate_time_offset = true;
  options.initial_std.time_offset_s = 0.01;
  const SimRunResult result = runMsckfOnSimulation(sim, options, 5);
  ASSERT_TRUE(result.finite);
  EXPECT_NEAR(result.final_state.td_s, 0.008, 0.001);
  EXPECT_LT(result.final_position_error_m, 0.01 * result.distance_m);
}

// Online extrinsic calibration from a 1 deg / 3 cm wrong start.
TEST(MsckfSimulation, EstimatesExtrinsicOnline) {
  const FeatureSimulation sim(shortRun(12, 20.0));
  MsckfOptions options = test::simulationFilterOptions(sim);
  options.estimate_extrinsic = true;
  options.initial_std.extrinsic_rotation_rad = 0.02;
  options.initial_std.extrinsic_position_m = 0.05;
  const SE3 truth = sim.T_B_C();
  options.T_B_C = SE3(truth.rotation() * so3::expQuat(Eigen::Vector3d(0.01, -0.01, 0.008)),
                      truth.translation() + Eigen::Vector3d(0.03, -0.02, 0.01));
  const SimRunResult result = runMsckfOnSimulation(sim, options, 6);
  ASSERT_TRUE(result.finite);
  const SE3& estimate = result.final_state.T_B_C;
  EXPECT_LT(so3::angle(truth.rotation().conjugate() * estimate.rotation()), 0.003);   // from 0.0164 rad
  EXPECT_LT((truth.translation() - estimate.translation()).norm(), 0.015);           // from 0.037 m
}

// The Estimator wrapper driven by the runner, the front end being a function that
// returns the simulated tracks of the frame; a 12 ms time offset (more than two IMU
// periods) is estimated, so frames wait for the IMU to reach t_cam + td.
TEST(MsckfEstimator, RunsThroughTheRunnerWithFrontendFunction) {
  FeatureSimOptions sim_options = shortRun(13, 15.0);
  sim_options.time_offset_ns = 12'000'000;
  sim_options.missing_frames = {40, 41, 120};
  const FeatureSimulation sim(sim_options);
  MsckfEstimatorOptions options;
  options.filter = test::simulationFilterOptions(sim);
  options.filter.estimate_time_offset = true;
  options.filter.time_offset_ns = 10'000'000;
  options.filter.initial_std.time_offset_s = 0.005;
  MsckfEstimator estimator(options, [&](const FrameInput& frame) { return sim.frames()[frame.index].observations; });
  RunnerInput input;
  input.imu = sim.imu();
  for (std::size_t i = 0; i < sim.frames().size(); ++i) input.frames.push_back({sim.frames()[i].t_ns, i, !sim.frames()[i].missing});
  static const std::uint8_t pixel = 0;
  input.load_image = [](const FrameSlot&) {
    Image image;
    image.width = image.height = 1;
    image.stride = 1;
    image.data = &pixel;
    return image;
  };
  input.ground_truth_state = [&](TimestampNs t) { return std::optional<ImuState>(sim.trueState(t)); };
  RunnerOptions runner_options;
  runner_options.initialize_from_ground_truth = true;
  const RunResult result = runEstimator(estimator, input, runner_options);
  EXPECT_EQ(estimator.name(), "msckf");
  EXPECT_TRUE(result.diagnostics.initialized_from_ground_truth);
  EXPECT_EQ(result.diagnostics.frames_missing, 3u);
  EXPECT_TRUE(result.diagnostics.failures.empty());
  // Every frame but possibly the last (its IMU time lies past the recorded IMU) has a pose.
  EXPECT_GE(result.trajectory.size(), sim.frames().size() - 1);
  EXPECT_GT(result.diagnostics.counters.at("mean_features_used"), 5.0);
  EXPECT_GT(result.diagnostics.timings_ms.at("filter"), 0.0);
  const StampedPose& last = result.trajectory.back();
  const ImuState truth = sim.trueState(last.t_ns + secondsToNs(0.012));
  EXPECT_LT((truth.p_W_B - last.T_W_B.translation()).norm(), 0.01 * FeatureSimulation::distance(0.0, 15.0));
  EXPECT_NEAR(estimator.filter().state().td_s, 0.012, 0.001);
}

}  // namespace
}  // namespace ssf
