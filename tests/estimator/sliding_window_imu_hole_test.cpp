// Bridged IMU holes (imu_preintegration.h, ImuHoleModel) and the gyro floor of learned
// rotations (LearnedResidualOptions::gyro_measured_rotation_variance):
//  - the hole covariance by hand (k-fold integrated Brownian motion), its growth with the
//    hole's length, zero bias rows, positive semi-definite;
//  - a step integrated as a hole carries exactly that extra covariance on top of the normal
//    step, its bias blocks unchanged, and keeps it through repropagate;
//  - integrateRange marks only the steps inside a real sample gap, also a gap cut by t1;
//  - the hybrid on the feature-level simulation with a 0.25 s IMU hole every 2 s: with the
//    hole model the trajectory stays within 0.35 m RMSE, where the former global information
//    scale (1e-4 on all 15 dims, which also gives up the biases' information) exceeds it
//    (measured 0.31 m against 0.39 m, rotation 0.67 against 1.2 deg, final gyro-bias error
//    0.0014 against 0.0029 rad/s);
//  - a network whose rotations drift (0.1 deg per pair about roll and pitch) while it
//    claims 0.05 deg: with the gyro floor alone (no consistency check) the window follows
//    the gyroscope; without it the attitude and then the position drift away;
//  - an accelerometer that turns bad for good: most learned measurements then fail the
//    outlier test, the divergence check (FailureDetectionOptions::learned_divergence_frames)
//    re-initializes on the network's velocity; without it the window drifts on the IMU.
#include <cmath>
#include <vector>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include "sliding_window_sim_run.h"
#include "ssf/estimator/optimizer/imu_preintegration.h"

namespace ssf::optimizer {
namespace {

using Index = PreintegrationIndex;

TEST(ImuHoleModel, CovarianceByHand) {
  ImuHoleModel model;
  model.angular_acceleration_density = 2.0;
  model.jerk_density = 5.0;
  const double t = 0.05, a = 9.81;
  const PreintegrationCovariance c = holeMotionCovariance(t, a, model);
  const double qw2 = 4.0, qa2 = 25.0, tilt2 = a * a * qw2;
  EXPECT_NEAR(c(Index::kRotation, Index::kRotation), qw2 * std::pow(t, 3) / 3.0, 1e-15);
  EXPECT_NEAR(c(Index::kVelocity + 1, Index::kVelocity + 1), qa2 * std::pow(t, 3) / 3.0 + tilt2 * std::pow(t, 5) / 20.0,
              1e-15);
  EXPECT_NEAR(c(Index::kPosition + 2, Index::kPosition + 2),
              qa2 * std::pow(t, 5) / 20.0 + tilt2 * std::pow(t, 7) / 252.0, 1e-18);
  EXPECT_NEAR(c(Index::kVelocity, Index::kPosition), qa2 * std::pow(t, 4) / 8.0 + tilt2 * std::pow(t, 6) / 72.0, 1e-16);
  EXPECT_EQ(c(Index::kVelocity, Index::kPosition + 1), 0.0);   // isotropic: no cross-axis terms
  // Biases do not jump in a hole: no bias rows or columns.
  EXPECT_EQ(c.bottomRows<6>().norm(), 0.0);
  EXPECT_EQ(c.rightCols<6>().norm(), 0.0);
  // Positive definite on the motion rows (the v-p block is the covariance of a real process).
  const Eigen::Matrix<double, 9, 9> motion = c.topLeftCorner<9, 9>();
  const Eigen::LLT<Eigen::Matrix<double, 9, 9>> llt(motion);
  EXPECT_EQ(llt.info(), Eigen::Success);
  // Twice the hole: rotation variance x8 (τ³), position at least x32 (τ⁵).
  const PreintegrationCovariance c2 = holeMotionCovariance(2.0 * t, a, model);
  EXPECT_NEAR(c2(0, 0) / c(0, 0), 8.0, 1e-9);
  EXPECT_GE(c2(Index::kPosition, Index::kPosition) / c(Index::kPosition, Index::kPosition), 32.0 - 1e-9);
}

TEST(ImuHoleModel, HoleStepAddsItsCovarianceAndSurvivesRepropagation) {
  const ImuNoise noise;
  const Eigen::Vector3d bg(0.01, -0.02, 0.005), ba(0.1, 0.05, -0.2);
  const Eigen::Vector3d gyro(0.3, -0.5, 0.8), accel(0.4, -1.0, 9.9);
  ImuHoleModel model;
  ImuPreintegration plain(bg, ba, noise), hole(bg, ba, noise);
  plain.integrate(0.05, gyro, accel);
  hole.integrateHole(0.05, gyro, accel, model);
  const PreintegrationCovariance extra = holeMotionCovariance(0.05, (accel - ba).norm(), model);
  EXPECT_LT((hole.covariance() - plain.covariance() - extra).norm(), 1e-15);
  // Same deltas and bias blocks: a hole changes the weight, not the mean.
  EXPECT_EQ(hole.deltaPosition(), plain.deltaPosition());
  const Eigen::Matrix<double, 6, 6> bias_hole = hole.covariance().bottomRightCorner<6, 6>();
  const Eigen::Matrix<double, 6, 6> bias_plain = plain.covariance().bottomRightCorner<6, 6>();
  EXPECT_EQ(bias_hole, bias_plain);
  EXPECT_DOUBLE_EQ(hole.holeTime(), 0.05);
  EXPECT_EQ(plain.holeTime(), 0.0);
  // A later normal step propagates it; repropagation at the same bias reproduces it.
  hole.integrate(0.005, gyro, accel);
  const PreintegrationCovariance before = hole.covariance();
  hole.repropagate(bg, ba);
  EXPECT_LT((hole.covariance() - before).norm(), 1e-15 * before.norm());
  EXPECT_DOUBLE_EQ(hole.holeTime(), 0.05);
}

TEST(ImuHoleModel, IntegrateRangeMarksOnlyRealGaps) {
  // 200 Hz samples over [0, 1] s with [0.40, 0.45] missing: one 55 ms gap (0.395 -> 0.45).
  std::vector<ImuSample> samples;
  for (int k = 0; k <= 200; ++k) {
    const double t = 0.005 * k;
    if (t > 0.396 && t < 0.449) continue;
    samples.push_back({secondsToNs(t), Eigen::Vector3d(0.1, 0.2, 0.3), Eigen::Vector3d(0.0, 0.0, 9.81)});
  }
  BridgedHoles holes;
  holes.max_gap_s = 0.03;
  ImuPreintegration with(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), ImuNoise{});
  integrateRange(with, samples, secondsToNs(0.2), secondsToNs(0.6), &holes);
  EXPECT_NEAR(with.holeTime(), 0.055, 1e-9);
  ImuPreintegration without(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), ImuNoise{});
  integrateRange(without, samples, secondsToNs(0.2), secondsToNs(0.6));
  EXPECT_EQ(without.holeTime(), 0.0);
  EXPECT_GT(with.covariance()(Index::kPosition, Index::kPosition),
            10.0 * without.covariance()(Index::kPosition, Index::kPosition));
  // A range ending inside the gap bridges only its own part of it (0.395 -> 0.42).
  ImuPreintegration cut(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), ImuNoise{});
  integrateRange(cut, samples, secondsToNs(0.2), secondsToNs(0.42), &holes);
  EXPECT_NEAR(cut.holeTime(), 0.025, 1e-9);
}

struct HoleRun {
  test::TrajectoryErrors errors;
  double max_gyro_bias_error = 0.0;   ///< [rad/s] at the end of the run, estimate vs truth
  std::size_t failures = 0;
  double gaps = 0.0;
};

// A hole of length_s every period_s (after 1.5 s), as the missing_imu degradation makes them.
HoleRun runWithHoles(const test::FeatureSimulation& sim, const SlidingWindowOptions& options, double period_s,
                     double length_s) {
  SlidingWindowEstimator estimator(options,
                                   std::make_shared<test::GroundTruthReplaySource>(sim, test::replayVariance(), 7));
  RunnerInput input = test::simulationRunnerInput(sim);
  std::vector<ImuSample> kept;
  for (const ImuSample& s : input.imu) {
    const double t = nsToSeconds(s.t_ns);
    const double phase = t / period_s - std::floor(t / period_s);
    if (t > 1.5 && phase * period_s > 0.5 && phase * period_s < 0.5 + length_s) continue;
    kept.push_back(s);
  }
  input.imu = kept;
  HoleRun run;
  RunnerOptions runner_options;
  runner_options.initialize_from_ground_truth = true;
  const RunResult result = runEstimator(estimator, input, runner_options);
  run.errors = test::trajectoryErrors(sim, result.trajectory);
  run.failures = result.diagnostics.failures.size();
  run.gaps = result.diagnostics.counters.at("imu_gaps_bridged");
  if (const auto state = estimator.currentState()) {
    run.max_gyro_bias_error = (state->gyro_bias - sim.trueState(state->t_ns).gyro_bias).norm();
  }
  return run;
}

TEST(SlidingWindowImuHoles, HoleModelKeepsBiasesAndTrajectory) {
  const test::FeatureSimulation sim(test::simOptions(41, 20.0));
  SlidingWindowOptions options = test::slidingWindowSimulationOptions(sim, SlidingWindowMode::kHybrid);
  const double period = 2.0, length = 0.25;   // 5 frame intervals missing every 2 s
  const HoleRun modelled = runWithHoles(sim, options, period, length);
  SlidingWindowOptions legacy = options;   // what the window did before: one scale on all 15 dims
  legacy.imu_hole.angular_acceleration_density = 0.0;
  legacy.imu_hole.jerk_density = 0.0;
  legacy.imu_gap_information_scale = 1e-4;
  const HoleRun scaled = runWithHoles(sim, legacy, period, length);
  std::cout << "IMU hole of 0.25 s every 2 s (" << modelled.gaps << " bridged): hole model rmse "
            << modelled.errors.position_rmse_m << " m, rotation " << modelled.errors.rotation_rmse_rad * 180.0 / M_PI
            << " deg, final gyro-bias error " << modelled.max_gyro_bias_error << " rad/s, " << modelled.failures
            << " failures; global scale 1e-4: rmse " << scaled.errors.position_rmse_m << " m, rotation "
            << scaled.errors.rotation_rmse_rad * 180.0 / M_PI << " deg, gyro-bias error "
            << scaled.max_gyro_bias_error << " rad/s, " << scaled.failures << " failures\n";
  ASSERT_TRUE(modelled.errors.finite);
  EXPECT_GE(modelled.gaps, 40.0);
  EXPECT_EQ(modelled.failures, 0u);
  EXPECT_EQ(modelled.errors.poses, sim.frames().size());
  // Stated tolerance (measured 0.31 m, 0.67 deg, final gyro-bias error 0.0014 rad/s; the
  // global scale 0.39 m, 1.2 deg, 0.0029 rad/s).
  EXPECT_LT(modelled.errors.position_rmse_m, 0.35);
  EXPECT_LT(modelled.errors.rotation_rmse_rad, 1.0 * M_PI / 180.0);
  EXPECT_GT(scaled.errors.position_rmse_m, 0.35);
  EXPECT_LT(modelled.errors.rotation_rmse_rad, 0.7 * scaled.errors.rotation_rmse_rad);
  EXPECT_LT(modelled.max_gyro_bias_error, 0.75 * scaled.max_gyro_bias_error);
}

/// True relative poses whose rotation drifts by drift_rad per pair about body x and y.
class DriftingRotationSource final : public RelativePoseSource {
 public:
  DriftingRotationSource(const test::FeatureSimulation& sim, double drift_rad)
      : inner_(sim, test::confidentNetworkVariance(), 13), drift_rad_(drift_rad) {}
  std::string name() const override { return "drifting-rotation"; }
  void feedImu(const ImuSample& sample) override { inner_.feedImu(sample); }
  std::optional<RelativePoseMeasurement> feedFrame(const FrameInput& frame) override {
    std::optional<RelativePoseMeasurement> m = inner_.feedFrame(frame);
    if (m) {
      Vector6d error = Vector6d::Zero();
      error.segment<2>(3) = Eigen::Vector2d(drift_rad_, -drift_rad_);
      m->T_prev_curr = m->T_prev_curr * SE3::exp(error);
    }
    return m;
  }
  void reset() override { inner_.reset(); }

 private:
  test::GroundTruthReplaySource inner_;
  double drift_rad_;
};

TEST(SlidingWindowGyroFloor, DriftingLearnedRotationDoesNotTiltTheWindow) {
  const test::FeatureSimulation sim(test::simOptions(42, 20.0));
  auto run = [&](double floor) {
    SlidingWindowOptions options = test::slidingWindowSimulationOptions(sim, SlidingWindowMode::kHybrid);
    options.learned.rotation_consistency_frames = 0;   // the floor alone
    options.learned.gyro_measured_rotation_variance = floor;
    SlidingWindowEstimator estimator(options, std::make_shared<DriftingRotationSource>(sim, 0.1 * M_PI / 180.0));
    const RunResult result = test::runFromGroundTruth(sim, estimator);
    return std::make_pair(test::trajectoryErrors(sim, result.trajectory), result.diagnostics.failures.size());
  };
  const auto [floored, floored_failures] = run(1e-2);
  const auto [unfloored, unfloored_failures] = run(0.0);
  std::cout << "drifting learned rotation: with the gyro floor rmse " << floored.position_rmse_m << " m, rotation "
            << floored.rotation_rmse_rad * 180.0 / M_PI << " deg; without: rmse " << unfloored.position_rmse_m
            << " m, rotation " << unfloored.rotation_rmse_rad * 180.0 / M_PI << " deg, " << unfloored_failures
            << " failures\n";
  ASSERT_TRUE(floored.finite);
  EXPECT_EQ(floored_failures, 0u);
  // Stated tolerance (measured 0.18 m, 0.61 deg; without the floor 2.5 m, 6.9 deg).
  EXPECT_LT(floored.position_rmse_m, 0.4);
  EXPECT_LT(floored.rotation_rmse_rad, 1.2 * M_PI / 180.0);
  EXPECT_GT(unfloored.position_rmse_m, 4.0 * floored.position_rmse_m);
  EXPECT_GT(unfloored.rotation_rmse_rad, 3.0 * floored.rotation_rmse_rad);
}

// The IMU turns bad for good at 8 s (an accelerometer offset of 3 m/s² the bias random walk
// cannot follow): the IMU prediction leaves the truth, the learned measurements fail the
// outlier test frame after frame, and the divergence check re-initializes the window on
// the network's velocity instead of letting it drift on the IMU.
TEST(SlidingWindowDivergence, LearnedRejectionsTriggerRecovery) {
  const test::FeatureSimulation sim(test::simOptions(43, 16.0));
  auto run = [&](int divergence_frames) {
    SlidingWindowOptions options = test::slidingWindowSimulationOptions(sim, SlidingWindowMode::kHybrid);
    options.failure.learned_divergence_frames = divergence_frames;
    SlidingWindowEstimator estimator(options,
                                     std::make_shared<test::GroundTruthReplaySource>(sim, test::replayVariance(), 9));
    RunnerInput input = test::simulationRunnerInput(sim);
    for (ImuSample& s : input.imu) {
      if (nsToSeconds(s.t_ns) > 8.0) s.accel += Eigen::Vector3d(3.0, -2.0, 1.0);
    }
    RunnerOptions runner_options;
    runner_options.initialize_from_ground_truth = true;
    const RunResult result = runEstimator(estimator, input, runner_options);
    std::size_t divergences = 0;
    for (const FailureEvent& f : result.diagnostics.failures) {
      if (f.reason.find("divergence") != std::string::npos) ++divergences;
    }
    return std::make_tuple(test::trajectoryErrors(sim, result.trajectory), divergences,
                           result.diagnostics.counters.at("learned_rejected"));
  };
  const auto [checked, divergences, rejected] = run(20);
  const auto [unchecked, unchecked_divergences, unchecked_rejected] = run(0);
  std::cout << "accelerometer offset from 8 s: with the divergence check rmse " << checked.position_rmse_m
            << " m, final " << checked.final_position_error_m << " m, " << divergences << " recoveries, " << rejected
            << " rejected; without: rmse " << unchecked.position_rmse_m << " m, final "
            << unchecked.final_position_error_m << " m, " << unchecked_rejected << " rejected\n";
  ASSERT_TRUE(checked.finite);
  EXPECT_EQ(checked.poses, sim.frames().size());
  // Stated tolerance (measured: rmse 2.0 m, final 2.4 m, 1 recovery; without the check
  // 25 m, final 74 m, 104 measurements rejected).
  EXPECT_GE(divergences, 1u);
  EXPECT_LT(checked.position_rmse_m, 3.0);
  EXPECT_GT(unchecked.position_rmse_m, 5.0 * checked.position_rmse_m);
  EXPECT_EQ(unchecked_divergences, 0u);
}

}  // namespace
}  // namespace ssf::optimizer
