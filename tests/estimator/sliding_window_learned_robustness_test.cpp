// The hybrid sliding window against a bad network, on the feature-level simulation
// through the runner (started from ground truth):
//  - replaying recorded learned measurements (ReplayedRelativePoseSource, what
//    `ssf run -e hybrid-replay` feeds) reproduces the recorded run: bit for bit from
//    memory, to a few millimetres through the CSV of `ssf run --measurements`;
//  - a network whose rotations drift (0.1 deg per pair about roll and pitch, as the
//    shipped weights do on the simulated MAV) while it claims 0.05 deg, with gross
//    outliers at a tiny claimed variance and two holes in the IMU stream: with the
//    gyro consistency check and the outlier test the window stays near the truth and
//    reports no failure; without the check (rotation_consistency_frames = 0) the same
//    run drifts away; the same with the translation-bias state on;
//  - a network whose translation errors are a slow Gauss-Markov process (as the shipped
//    networks' are, lag-1 correlation 0.94-1.00 on the car and MAV) while it claims them
//    white: the translation-bias state (the default) estimates the slow part and beats the
//    white weighting; on a white network the whiteness check turns it off.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>
#include <random>

#include <gtest/gtest.h>

#include "sliding_window_sim_run.h"
#include "ssf/estimator/optimizer/learned_rotation_consistency.h"
#include "ssf/estimator/optimizer/learned_translation_whiteness.h"
#include "ssf/estimator/optimizer/replayed_relative_pose_source.h"
#include "ssf/evaluation/relative_pose_csv.h"
#include "test_data.h"

namespace ssf::optimizer {
namespace {

using test::FeatureSimOptions;
using test::FeatureSimulation;
using test::TrajectoryErrors;

/// The true relative poses made bad in the ways a network is bad: a rotation drift per
/// pair about body x and y, and every `outlier_every`-th pair a gross error, while the
/// claimed variance stays small. Seeded white noise of the claimed size on top.
class BadNetworkSource final : public RelativePoseSource {
 public:
  BadNetworkSource(const FeatureSimulation& sim, double drift_rad, int outlier_every, std::uint64_t seed)
      : inner_(sim, test::confidentNetworkVariance(), seed), drift_rad_(drift_rad), outlier_every_(outlier_every) {}

  std::string name() const override { return "bad-network"; }
  void feedImu(const ImuSample& sample) override { inner_.feedImu(sample); }
  std::optional<RelativePoseMeasurement> feedFrame(const FrameInput& frame) override {
    std::optional<RelativePoseMeasurement> m = inner_.feedFrame(frame);
    if (!m) return m;
    Vector6d error = Vector6d::Zero();
    error.segment<2>(3) = Eigen::Vector2d(-drift_rad_, drift_rad_);
    if (++pairs_ % outlier_every_ == 0) {
      error.head<3>() = Eigen::Vector3d(0.3, -0.2, 0.1);            // 0.4 m
      error.tail<3>() += Eigen::Vector3d(0.05, 0.08, -0.06);        // 6 deg
      m->variance.head<3>().setConstant(1e-6);                      // and "sure" of it
      m->variance.tail<3>().setConstant(1e-8);
      ++outliers_;
    }
    m->T_prev_curr = m->T_prev_curr * SE3::exp(error);
    return m;
  }
  void reset() override { inner_.reset(); }
  int outliers() const { return outliers_; }

 private:
  test::GroundTruthReplaySource inner_;
  double drift_rad_;
  int outlier_every_;
  int pairs_ = 0;
  int outliers_ = 0;
};

TEST(SlidingWindowReplay, RecordedMeasurementsReproduceTheRun) {
  FeatureSimOptions sim_options = test::simOptions(31, 10.0);
  for (int f : {40, 41, 90}) sim_options.missing_frames.push_back(f);
  sim_options.imu_gap_start_s = 5.0;
  sim_options.imu_gap_end_s = 5.2;
  const FeatureSimulation sim(sim_options);
  const SlidingWindowOptions options = test::slidingWindowSimulationOptions(sim, SlidingWindowMode::kHybrid);

  SlidingWindowEstimator recorded(options, std::make_shared<test::GroundTruthReplaySource>(sim, test::replayVariance(), 5));
  const RunResult original = test::runFromGroundTruth(sim, recorded);
  const std::vector<RelativePoseMeasurement>& measurements = recorded.learnedMeasurements();
  ASSERT_EQ(measurements.size(), sim.frames().size() - 1);

  auto from_memory = std::make_shared<ReplayedRelativePoseSource>(measurements);
  SlidingWindowEstimator replayed(options, from_memory);
  const RunResult again = test::runFromGroundTruth(sim, replayed);
  EXPECT_EQ(from_memory->replayed(), measurements.size());
  EXPECT_EQ(from_memory->unmatched(), 0u);
  ASSERT_EQ(again.trajectory.size(), original.trajectory.size());
  for (std::size_t k = 0; k < original.trajectory.size(); ++k) {
    ASSERT_EQ(again.trajectory[k].t_ns, original.trajectory[k].t_ns);
    ASSERT_EQ(again.trajectory[k].T_W_B.translation(), original.trajectory[k].T_W_B.translation()) << "pose " << k;
    ASSERT_EQ(again.trajectory[k].T_W_B.rotation().coeffs(), original.trajectory[k].T_W_B.rotation().coeffs());
  }

  // Through the CSV `ssf run --measurements` writes and `--replay-measurements` reads.
  const std::filesystem::path csv = test::makeTempDir("replay") / "measurements.csv";
  {
    std::ofstream out(csv);
    out << relativePoseCsvHeader() << "\n";
    for (const RelativePoseMeasurement& m : measurements) out << toCsvRow(m) << "\n";
  }
  auto from_csv = std::make_shared<ReplayedRelativePoseSource>(markPredictedVariances(evaluation::readRelativePoseCsv(csv)));
  SlidingWindowEstimator from_file(options, from_csv);
  const RunResult via_csv = test::runFromGroundTruth(sim, from_file);
  ASSERT_EQ(via_csv.trajectory.size(), original.trajectory.size());
  double max_dp = 0.0, max_dr = 0.0;
  for (std::size_t k = 0; k < original.trajectory.size(); ++k) {
    const SE3& a = original.trajectory[k].T_W_B;
    const SE3& b = via_csv.trajectory[k].T_W_B;
    max_dp = std::max(max_dp, (a.translation() - b.translation()).norm());
    max_dr = std::max(max_dr, so3::angle(a.rotation().conjugate() * b.rotation()));
  }
  // Not bit for bit: the CSV stores the rotation as a rotation vector, and exp(log(q))
  // differs from q by ~1e-16, which the per-frame solves (8 Levenberg-Marquardt
  // iterations, discrete step acceptances) amplify; measured 0.016 mm / 0.0002 deg at
  // most over 10 s, against an estimator error of decimetres.
  std::cout << "replay through the CSV: max difference " << max_dp << " m, " << max_dr * 180.0 / M_PI << " deg\n";
  EXPECT_LT(max_dp, 1e-3);
  EXPECT_LT(max_dr, 1e-4);
  EXPECT_EQ(via_csv.diagnostics.failures.size(), original.diagnostics.failures.size());

  // A duplicated pair is a bad recording, not a choice.
  std::vector<RelativePoseMeasurement> duplicated = {measurements[0], measurements[0]};
  EXPECT_THROW(ReplayedRelativePoseSource{duplicated}, std::invalid_argument);
}

TEST(SlidingWindowLearnedRobustness, DriftingOverconfidentNetworkWithOutliersAndImuHoles) {
  FeatureSimOptions sim_options = test::simOptions(32, 20.0);
  sim_options.imu_gap_start_s = 7.0;
  sim_options.imu_gap_end_s = 7.2;
  // Two holes: FeatureSimOptions holds one, the second is cut from the runner input below.
  const FeatureSimulation sim(sim_options);
  const double distance = FeatureSimulation::distance(0.0, 20.0);
  const double drift = 0.1 * M_PI / 180.0;

  auto run = [&](int consistency_frames, int* outliers) {
    SlidingWindowOptions options = test::slidingWindowSimulationOptions(sim, SlidingWindowMode::kHybrid);
    options.learned.rotation_consistency_frames = consistency_frames;
    // The consistency check in isolation (the gyro floor alone would also hold it:
    // sliding_window_imu_hole_test.cpp).
    options.learned.gyro_measured_rotation_variance = 0.0;
    auto source = std::make_shared<BadNetworkSource>(sim, drift, 25, 11);
    SlidingWindowEstimator estimator(options, source);
    RunnerInput input = test::simulationRunnerInput(sim);
    const TimestampNs cut_from = secondsToNs(13.0), cut_to = secondsToNs(13.15);
    input.imu.erase(std::remove_if(input.imu.begin(), input.imu.end(),
                                   [&](const ImuSample& s) { return s.t_ns >= cut_from && s.t_ns < cut_to; }),
                    input.imu.end());
    RunnerOptions runner_options;
    runner_options.initialize_from_ground_truth = true;
    RunResult result = runEstimator(estimator, input, runner_options);
    if (outliers) *outliers = source->outliers();
    return result;
  };

  int outliers = 0;
  const RunResult checked = run(40, &outliers);
  const RunResult unchecked = run(0, nullptr);
  const TrajectoryErrors e = test::trajectoryErrors(sim, checked.trajectory);
  const TrajectoryErrors e_unchecked = test::trajectoryErrors(sim, unchecked.trajectory);
  ASSERT_TRUE(e.finite);
  std::cout << "bad network (" << outliers << " outliers): with the gyro check rmse " << e.position_rmse_m
            << " m, final " << e.final_position_error_m << " m, rotation rmse " << e.rotation_rmse_rad * 180.0 / M_PI
            << " deg; without: rmse " << e_unchecked.position_rmse_m << " m, final "
            << e_unchecked.final_position_error_m << " m, rotation rmse "
            << e_unchecked.rotation_rmse_rad * 180.0 / M_PI << " deg, " << unchecked.diagnostics.failures.size()
            << " failures, over " << distance << " m; " << checked.diagnostics.counters.at("learned_rejected")
            << " measurements rejected\n";
  EXPECT_GE(outliers, 15);
  EXPECT_TRUE(checked.diagnostics.failures.empty());
  EXPECT_EQ(checked.trajectory.size(), sim.frames().size());
  EXPECT_GE(checked.diagnostics.counters.at("imu_gaps_bridged"), 6.0);   // 0.2 s + 0.15 s holes
  EXPECT_GT(checked.diagnostics.counters.at("learned_rotation_mean_inflation"), 10.0);
  EXPECT_GE(checked.diagnostics.counters.at("learned_rejected"), 10.0);   // most of the 15 outliers
  // Stated tolerance (measured: rmse 0.32 m, final 0.20 m, rotation 1.5 deg; without the
  // check 3.0 m, 3.0 m, 9.7 deg): position RMSE 0.6 m, final error 4 % of the 24 m path,
  // rotation RMSE 2.5 deg.
  EXPECT_LT(e.position_rmse_m, 0.6);
  EXPECT_LT(e.final_position_error_m, 0.04 * distance);
  EXPECT_LT(e.rotation_rmse_rad, 2.5 * M_PI / 180.0);
  // The check is what keeps it there.
  EXPECT_GT(e_unchecked.position_rmse_m, 3.0 * e.position_rmse_m);
}

/// The true relative poses with a slowly varying translation error e_k = φ e_{k−1} + η
/// (stationary std `slow_std` per axis, correlation time `tau` pairs) on top of white
/// noise (`white_std`), claiming the total variance slow² + white² as if it were white.
class CorrelatedNetworkSource final : public RelativePoseSource {
 public:
  CorrelatedNetworkSource(const FeatureSimulation& sim, double slow_std, double white_std, double tau, std::uint64_t seed)
      : inner_(sim, whiteVariance(white_std), seed), slow_std_(slow_std), white_std_(white_std),
        phi_(std::exp(-1.0 / tau)), rng_(seed + 1) {
    std::normal_distribution<double> normal(0.0, slow_std_);
    for (int a = 0; a < 3; ++a) error_[a] = normal(rng_);   // started stationary
  }

  std::string name() const override { return "correlated-network"; }
  void feedImu(const ImuSample& sample) override { inner_.feedImu(sample); }
  std::optional<RelativePoseMeasurement> feedFrame(const FrameInput& frame) override {
    std::optional<RelativePoseMeasurement> m = inner_.feedFrame(frame);
    if (!m) return m;
    std::normal_distribution<double> innovation(0.0, slow_std_ * std::sqrt(1.0 - phi_ * phi_));
    for (int a = 0; a < 3; ++a) error_[a] = phi_ * error_[a] + innovation(rng_);
    m->T_prev_curr = SE3(m->T_prev_curr.rotation(), m->T_prev_curr.translation() + error_);
    m->variance.head<3>().setConstant(slow_std_ * slow_std_ + white_std_ * white_std_);
    return m;
  }
  void reset() override { inner_.reset(); }

 private:
  static Vector6d whiteVariance(double white_std) {
    Vector6d variance = test::replayVariance();
    variance.head<3>().setConstant(white_std * white_std);
    return variance;
  }
  test::GroundTruthReplaySource inner_;
  double slow_std_, white_std_, phi_;
  std::mt19937_64 rng_;
  Eigen::Vector3d error_ = Eigen::Vector3d::Zero();
};

/// Mean per-pair relative translation error |R_{k-1}ᵀ(p_k − p_{k−1}) − truth| [m]: the
/// paper's per-frame metric, which the network's slow error enters directly (the absolute
/// drift it causes is not observable to an IMU and a relative-pose measurement alone).
double meanPairTranslationError(const FeatureSimulation& sim, const Trajectory& trajectory) {
  const TimestampNs td_ns = sim.options().time_offset_ns;
  double sum = 0.0;
  for (std::size_t k = 1; k < trajectory.size(); ++k) {
    const SE3 truth_prev = sim.trueState(trajectory[k - 1].t_ns + td_ns).pose();
    const SE3 truth = sim.trueState(trajectory[k].t_ns + td_ns).pose();
    const Eigen::Vector3d estimated = (trajectory[k - 1].T_W_B.inverse() * trajectory[k].T_W_B).translation();
    sum += (estimated - (truth_prev.inverse() * truth).translation()).norm();
  }
  return trajectory.size() > 1 ? sum / static_cast<double>(trajectory.size() - 1) : 0.0;
}

TEST(SlidingWindowLearnedBias, EstimatesASlowTranslationErrorTheWhiteWeightingFollows) {
  const FeatureSimulation sim(test::simOptions(33, 20.0));
  const double slow = 0.02, white = 0.005, tau = 30.0;
  auto run = [&](double bias_frames, const std::shared_ptr<RelativePoseSource>& source) {
    SlidingWindowOptions options = test::slidingWindowSimulationOptions(sim, SlidingWindowMode::kHybrid);
    options.learned.translation_bias_correlation_frames = bias_frames;
    options.learned.translation_bias_fraction = slow * slow / (slow * slow + white * white);
    options.learned.translation_bias_max_std_m = 0.0;
    SlidingWindowEstimator estimator(options, source);
    return test::runFromGroundTruth(sim, estimator);
  };
  const RunResult white_weighting = run(0.0, std::make_shared<CorrelatedNetworkSource>(sim, slow, white, tau, 41));
  const RunResult with_bias = run(tau, std::make_shared<CorrelatedNetworkSource>(sim, slow, white, tau, 41));
  // The same bias state on a network whose errors are white (what the default assumes).
  const RunResult on_white = run(tau, std::make_shared<test::GroundTruthReplaySource>(sim, test::replayVariance(), 7));
  const RunResult default_on_white = run(0.0, std::make_shared<test::GroundTruthReplaySource>(sim, test::replayVariance(), 7));
  const TrajectoryErrors e_on_white = test::trajectoryErrors(sim, on_white.trajectory);
  const TrajectoryErrors e_default_on_white = test::trajectoryErrors(sim, default_on_white.trajectory);
  ASSERT_TRUE(test::trajectoryErrors(sim, with_bias.trajectory).finite && e_on_white.finite);
  const double pair_white = meanPairTranslationError(sim, white_weighting.trajectory);
  const double pair_bias = meanPairTranslationError(sim, with_bias.trajectory);
  std::cout << "slow translation error (2 cm per pair, tau 30 pairs; the network's own per-pair error ~3.4 cm): "
            << "per-pair error with the white weighting " << pair_white << " m, with the bias state " << pair_bias
            << " m; on a white network: rmse with the bias state " << e_on_white.position_rmse_m << " m, white weighting "
            << e_default_on_white.position_rmse_m << " m (slow share "
            << on_white.diagnostics.counters.at("learned_translation_slow_share") << ", on the correlated network "
            << with_bias.diagnostics.counters.at("learned_translation_slow_share") << ")\n";
  EXPECT_TRUE(with_bias.diagnostics.failures.empty());
  EXPECT_EQ(with_bias.trajectory.size(), sim.frames().size());
  // Stated tolerances (measured: per pair 0.028 m white, 0.015 m with the state, slow share
  // 0.83; on a white network RMSE 0.135 m against the white weighting's 0.144 m, slow share
  // 0.02): the state cuts the per-pair error the white weighting leaves by at least 40 %;
  // on a white network the whiteness check keeps it white, costing at most 25 % RMSE.
  EXPECT_LT(pair_bias, 0.6 * pair_white);
  EXPECT_LT(e_on_white.position_rmse_m, 1.25 * e_default_on_white.position_rmse_m);
  EXPECT_GT(with_bias.diagnostics.counters.at("learned_translation_slow_share"), 0.6);
  EXPECT_LT(on_white.diagnostics.counters.at("learned_translation_slow_share"), 0.1);
  EXPECT_TRUE(on_white.diagnostics.failures.empty());
}

// The white share by hand: white errors of the claimed size give 1, a constant error 0, a
// slow Gauss-Markov error about (1 − φ); too few samples give nothing.
TEST(LearnedTranslationWhiteness, WhiteShareOfTheClaimedVariance) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double sigma = 0.02;
  const Eigen::Vector3d claimed = Eigen::Vector3d::Constant(sigma * sigma);
  LearnedTranslationWhiteness white(2000, 5);
  LearnedTranslationWhiteness slow(2000, 5);
  EXPECT_FALSE(white.whiteShare());
  const double phi = std::exp(-1.0 / 30.0);
  Eigen::Vector3d e_white_prev = Eigen::Vector3d::Zero(), e_slow = Eigen::Vector3d::Zero(), e_slow_prev;
  for (int a = 0; a < 3; ++a) e_slow[a] = sigma * normal(rng);
  for (int k = 0; k < 2001; ++k) {
    Eigen::Vector3d e_white;
    for (int a = 0; a < 3; ++a) e_white[a] = sigma * normal(rng);
    e_slow_prev = e_slow;
    for (int a = 0; a < 3; ++a) e_slow[a] = phi * e_slow[a] + sigma * std::sqrt(1.0 - phi * phi) * normal(rng);
    if (k > 0) {
      white.add(e_white - e_white_prev, 2.0 * claimed);
      slow.add(e_slow - e_slow_prev, 2.0 * claimed);
    }
    e_white_prev = e_white;
  }
  ASSERT_TRUE(white.whiteShare() && slow.whiteShare());
  // 2000 samples: the sample median of χ²(1) scatters by ~5 % relative (1 / (2 sqrt(n) f(m)) / m,
  // f the density at the median m = 0.455), more for overlapping differences: 0.2 is > 3σ.
  EXPECT_TRUE(((white.whiteShare()->array() - 1.0).abs() < 0.2).all()) << white.whiteShare()->transpose();
  EXPECT_TRUE(((slow.whiteShare()->array() - (1.0 - phi)).abs() < 0.01).all()) << slow.whiteShare()->transpose();
  const double bound = 1.0 + 2.0 * 2.33 / std::sqrt(2000.0);
  EXPECT_TRUE(white.whiteShareUpperBound()->isApprox(*white.whiteShare() * bound, 1e-12));
  LearnedTranslationWhiteness constant(10, 3);
  constant.add(Eigen::Vector3d::Zero(), claimed);
  constant.add(Eigen::Vector3d::Zero(), claimed);
  EXPECT_FALSE(constant.whiteShare());
  constant.add(Eigen::Vector3d::Zero(), claimed);
  constant.add(Eigen::Vector3d::Constant(std::nan("")), claimed);   // ignored
  ASSERT_TRUE(constant.whiteShare());
  EXPECT_TRUE(constant.whiteShare()->isZero());
  EXPECT_EQ(constant.samples(), 3u);
}

// The floor formula by hand: white errors keep their mean square, a drift is counted
// H − 1 more times, and too few samples give no floor.
TEST(LearnedRotationConsistency, FloorFromWhiteErrorsAndFromADrift) {
  LearnedRotationConsistency white(10, 3);
  white.add(Eigen::Vector3d(1e-3, 0.0, 0.0));
  white.add(Eigen::Vector3d(-1e-3, 0.0, 0.0));
  EXPECT_FALSE(white.varianceFloor());
  white.add(Eigen::Vector3d(1e-3, 0.0, 0.0));
  white.add(Eigen::Vector3d(-1e-3, 0.0, 0.0));
  white.add(Eigen::Vector3d(std::nan(""), 0.0, 0.0));   // ignored
  EXPECT_EQ(white.samples(), 4u);
  const Eigen::Vector3d floor = *white.varianceFloor();
  // median(d) = 0 (mean of the middle two), s² = 1e-6 / 0.454936.
  EXPECT_NEAR(floor.x(), 1e-6 / 0.454936, 1e-15);
  EXPECT_EQ(floor.y(), 0.0);

  LearnedRotationConsistency drift(10, 3);
  for (int k = 0; k < 10; ++k) drift.add(Eigen::Vector3d(2e-3, 0.0, 0.0));
  const double s2 = 4e-6 / 0.454936;
  const double drift2 = 4e-6 - s2 * M_PI / 20.0;
  EXPECT_NEAR(drift.varianceFloor()->x(), s2 + 9.0 * drift2, 1e-15);
  // The horizon forgets: after 10 white samples the drift is gone.
  for (int k = 0; k < 10; ++k) drift.add(Eigen::Vector3d(k % 2 ? 2e-3 : -2e-3, 0.0, 0.0));
  EXPECT_NEAR(drift.varianceFloor()->x(), s2, 1e-15);
}

}  // namespace
}  // namespace ssf::optimizer
