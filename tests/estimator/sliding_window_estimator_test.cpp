// The sliding-window estimator end to end on the feature-level simulation
// (feature_simulation.h) through the runner, started from ground truth:
//  - optimizer-classical (IMU + inverse-depth reprojection of the simulated tracks)
//    follows the truth within a drift bound;
//  - hybrid (IMU + learned relative poses) with a source replaying the true relative
//    poses plus seeded noise of known variance beats the same window on the IMU alone;
//  - the YAML form: the shipped file holds the defaults, bad values name their line;
//  - the learned weighting formula by hand.
// Missing inputs and divergence: sliding_window_robustness_test.cpp.
#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "sliding_window_sim_run.h"
#include "ssf/core/input_error.h"
#include "ssf/estimator/optimizer/learned_residual_weighting.h"
#include "ssf/estimator/optimizer/sliding_window_config.h"

namespace ssf::optimizer {
namespace {

using test::FeatureSimOptions;
using test::FeatureSimulation;
using test::TrajectoryErrors;
using test::simOptions;
using test::replayVariance;

TEST(SlidingWindowEstimator, ClassicalTracksGroundTruth) {
  const FeatureSimulation sim(simOptions(21, 20.0));
  SlidingWindowEstimator estimator(test::slidingWindowSimulationOptions(sim, SlidingWindowMode::kClassical), nullptr,
                                   test::simulatedFrontend(sim));
  const RunResult result = test::runFromGroundTruth(sim, estimator);
  EXPECT_EQ(estimator.name(), "optimizer-classical");
  EXPECT_TRUE(result.diagnostics.initialized_from_ground_truth);
  EXPECT_TRUE(result.diagnostics.failures.empty());
  EXPECT_EQ(result.trajectory.size(), sim.frames().size());
  EXPECT_EQ(estimator.windowFrames(), 10u);
  EXPECT_GT(result.diagnostics.counters.at("mean_features_in_window"), 50.0);
  EXPECT_GT(result.diagnostics.counters.at("marginalizations"), 300.0);
  const TrajectoryErrors e = test::trajectoryErrors(sim, result.trajectory);
  const double distance = FeatureSimulation::distance(0.0, 20.0);
  ASSERT_TRUE(e.finite);
  std::cout << "classical: rmse " << e.position_rmse_m << " m, final " << e.final_position_error_m << " m over "
            << distance << " m, rotation rmse " << e.rotation_rmse_rad << " rad\n";
  // The MSCKF's bound on the same simulation (msckf_simulation_test): 1 % of the distance.
  EXPECT_LT(e.final_position_error_m, 0.01 * distance);
  EXPECT_LT(e.position_rmse_m, 0.01 * distance);
  EXPECT_LT(e.rotation_rmse_rad, 0.01);
}

TEST(SlidingWindowEstimator, HybridWithNoisyLearnedPosesBeatsImuAlone) {
  const FeatureSimulation sim(simOptions(22, 20.0));
  const SlidingWindowOptions options = test::slidingWindowSimulationOptions(sim, SlidingWindowMode::kHybrid);
  auto source = std::make_shared<test::GroundTruthReplaySource>(sim, replayVariance(), 7);
  SlidingWindowEstimator hybrid(options, source);
  SlidingWindowEstimator imu_only(options);
  const RunResult with_learned = test::runFromGroundTruth(sim, hybrid);
  const RunResult without = test::runFromGroundTruth(sim, imu_only);
  EXPECT_EQ(hybrid.name(), "hybrid");
  EXPECT_TRUE(with_learned.diagnostics.failures.empty());
  EXPECT_GT(with_learned.diagnostics.counters.at("learned_factors"), 0.0);
  EXPECT_EQ(without.diagnostics.counters.at("learned_factors"), 0.0);
  const TrajectoryErrors e_hybrid = test::trajectoryErrors(sim, with_learned.trajectory);
  const TrajectoryErrors e_imu = test::trajectoryErrors(sim, without.trajectory);
  ASSERT_TRUE(e_hybrid.finite);
  ASSERT_TRUE(e_imu.finite);
  std::cout << "hybrid rmse " << e_hybrid.position_rmse_m << " m, IMU alone " << e_imu.position_rmse_m << " m\n";
  EXPECT_LT(e_hybrid.position_rmse_m, 0.5 * e_imu.position_rmse_m);
  // Integrating the noisy relative poses alone drifts like a random walk: 1 cm x sqrt(400) = 0.2 m
  // in translation plus the heading walk; the fused estimate must do at least that well.
  EXPECT_LT(e_hybrid.position_rmse_m, 0.3);
}

TEST(SlidingWindowConfig, ShippedFileHoldsTheDefaults) {
  const SlidingWindowOptions parsed =
      loadSlidingWindowOptions(std::string(SSF_SOURCE_DIR) + "/config/estimators/sliding_window.yaml");
  EXPECT_EQ(toYaml(parsed), toYaml(SlidingWindowOptions{}));
  // Round trip of a changed configuration.
  SlidingWindowOptions changed;
  changed.mode = SlidingWindowMode::kFull;
  changed.window_size = 20;
  changed.solver.linear_solver = LinearSolverKind::kSparseSchur;
  changed.learned.gate = LearnedResidualOptions::Gate::kVisual;
  changed.visual.loss.kind = RobustLossKind::kCauchy;
  changed.learned.imu_missing_variance_scale = 9.0;
  EXPECT_EQ(toYaml(parseSlidingWindowOptions(toYaml(changed), "round-trip")), toYaml(changed));
}

TEST(SlidingWindowConfig, BadValuesNameFileLineAndKey) {
  try {
    parseSlidingWindowOptions("msckf:\n  max_clones: 11\nsliding_window:\n  window_size: 10\n  solver:\n    max_iterations: 0\n", "bad.yaml");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "bad.yaml");
    EXPECT_EQ(e.line(), 6);
    EXPECT_EQ(e.field(), "sliding_window.solver.max_iterations");  // the path from the document root
  }
  try {
    parseSlidingWindowOptions("sliding_window:\n  learned:\n    loss: tukey\n", "bad.yaml");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.field(), "sliding_window.learned.loss");
  }
  EXPECT_THROW(parseSlidingWindowOptions("sliding_window:\n  windowsize: 10\n", "bad.yaml"), InputError);
  EXPECT_THROW(parseSlidingWindowOptions("sliding_window:\n  window_size: ten\n", "bad.yaml"), InputError);
  EXPECT_THROW(loadSlidingWindowOptions("/nonexistent/sliding_window.yaml"), InputError);
  // Constructing the estimator with options out of range is a programmer error.
  SlidingWindowOptions bad;
  bad.window_size = 1;
  EXPECT_THROW(SlidingWindowEstimator{bad}, std::invalid_argument);
}

// The learned weighting formula of LearnedResidualOptions, by hand.
TEST(LearnedResidualWeighting, VarianceScalesAndFusionGate) {
  LearnedResidualOptions options;
  RelativePoseMeasurement m;
  m.variance << 4e-4, 4e-4, 4e-4, 1e-6, 1e-6, 1e-6;
  m.has_predicted_variance = true;
  EXPECT_TRUE(effectiveLearnedVariance(m, options, PairImu::kMeasured).isApprox(m.variance));
  m.imu_missing = true;
  EXPECT_TRUE(effectiveLearnedVariance(m, options, PairImu::kMeasured).isApprox(4.0 * m.variance));
  m.image_missing = true;
  EXPECT_TRUE(effectiveLearnedVariance(m, options, PairImu::kMeasured).isApprox(400.0 * m.variance));
  m.imu_missing = m.image_missing = false;
  options.gate = LearnedResidualOptions::Gate::kVisual;
  options.gate_min_weight = 0.2;
  options.gate_exponent = 2.0;
  m.visual_selection = 0.5;   // w = 0.2 + 0.8 * 0.25 = 0.4
  EXPECT_NEAR(learnedFusionWeight(m, options), 0.4, 1e-12);
  EXPECT_TRUE(effectiveLearnedVariance(m, options, PairImu::kMeasured).isApprox(m.variance / 0.4));
  m.visual_selection = 0.0;
  EXPECT_NEAR(learnedFusionWeight(m, options), 0.2, 1e-12);
  m.has_predicted_variance = false;   // the configured variance, floored
  options.gate = LearnedResidualOptions::Gate::kNone;
  options.configured_rotation_variance = 1e-12;
  const Vector6d v = effectiveLearnedVariance(m, options, PairImu::kMeasured);
  EXPECT_DOUBLE_EQ(v(0), options.configured_translation_variance);
  EXPECT_DOUBLE_EQ(v(5), options.min_rotation_variance);
}

/// A measurement whose network predicted this variance.
RelativePoseMeasurement predictedMeasurement(const Vector6d& variance) {
  RelativePoseMeasurement m;
  m.variance = variance;
  m.has_predicted_variance = true;
  return m;
}

// translation_correlation_frames scales the translation entries only, before the floor and
// the missing-input scales, and only where the IMU measured the pair.
TEST(LearnedResidualWeighting, CorrelationFramesInflateTranslationOnly) {
  LearnedResidualOptions options;
  options.translation_correlation_frames = 25.0;
  RelativePoseMeasurement m = predictedMeasurement((Vector6d() << 4e-4, 1e-4, 2e-7, 1e-6, 2e-6, 3e-6).finished());
  Vector6d expected;
  expected << 1e-2, 2.5e-3, 5e-6, 1e-6, 2e-6, 3e-6;
  EXPECT_TRUE(effectiveLearnedVariance(m, options, PairImu::kMeasured).isApprox(expected, 1e-12));
  options.min_translation_variance = 1e-3;   // the floor applies to the inflated variance
  expected << 1e-2, 2.5e-3, 1e-3, 1e-6, 2e-6, 3e-6;
  EXPECT_TRUE(effectiveLearnedVariance(m, options, PairImu::kMeasured).isApprox(expected, 1e-12));
  m.imu_missing = true;
  EXPECT_TRUE(effectiveLearnedVariance(m, options, PairImu::kMeasured).isApprox(options.imu_missing_variance_scale * expected, 1e-12));
  m.imu_missing = false;
  expected << 1e-3, 1e-3, 1e-3, 1e-6, 2e-6, 3e-6;   // a bridged or gated pair: the network's own variance, floored
  EXPECT_TRUE(effectiveLearnedVariance(m, options, PairImu::kNotMeasured).isApprox(expected, 1e-12));
  EXPECT_THROW(parseSlidingWindowOptions("sliding_window:\n  learned:\n    translation_correlation_frames: 0.5\n",
                                         "bad.yaml"),
               InputError);
}

// The translation-bias split by hand: the slow part's std from the floored base variance
// (no missing-input scales), capped; the white part (1 − α) of the weighted variance.
TEST(LearnedResidualWeighting, TranslationBiasSplitsTheVariance) {
  LearnedResidualOptions options;
  options.translation_bias_correlation_frames = 30.0;
  RelativePoseMeasurement m = predictedMeasurement((Vector6d() << 4e-4, 1e-4, 2e-7, 1e-6, 2e-6, 3e-6).finished());
  m.image_missing = true;   // scales the white part only
  const Eigen::Vector3d alpha = Eigen::Vector3d::Constant(0.75);
  options.translation_bias_max_std_m = 0.0;
  EXPECT_TRUE(learnedTranslationBiasStd(m, options, alpha).isApprox(Eigen::Vector3d(std::sqrt(3e-4), std::sqrt(7.5e-5), std::sqrt(7.5e-7)), 1e-12));
  options.translation_bias_max_std_m = 0.01;
  EXPECT_TRUE(learnedTranslationBiasStd(m, options, alpha).isApprox(Eigen::Vector3d(0.01, std::sqrt(7.5e-5), std::sqrt(7.5e-7)), 1e-12));
  // Per-axis α (what the whiteness check gives).
  options.translation_bias_max_std_m = 0.0;
  EXPECT_TRUE(learnedTranslationBiasStd(m, options, Eigen::Vector3d(0.25, 0.5, 1.0))
                  .isApprox(Eigen::Vector3d(1e-2, std::sqrt(5e-5), 1e-3), 1e-12));   // z: the floored 1e-6
  Vector6d variance;
  variance << 4e-2, 1e-2, 1e-4, 1e-6, 2e-6, 3e-6;
  Vector6d white;
  white << 1e-2, 2.5e-3, 2.5e-5, 1e-6, 2e-6, 3e-6;
  EXPECT_TRUE(whiteLearnedVariance(variance, alpha).isApprox(white, 1e-12));
  // No predicted variance: the configured one.
  RelativePoseMeasurement configured;
  options.translation_bias_max_std_m = 0.0;
  EXPECT_TRUE(learnedTranslationBiasStd(configured, options, alpha)
                  .isApprox(Eigen::Vector3d::Constant(std::sqrt(0.75 * options.configured_translation_variance)), 1e-12));
  for (const char* bad : {"    translation_bias_fraction: 1.0\n", "    translation_bias_correlation_frames: -1\n",
                          "    translation_bias_max_std_m: -0.1\n", "    translation_bias_whiteness_frames: -1\n",
                          "    translation_bias_whiteness_min_samples: 0\n",
                          "    translation_bias_correlation_frames: 30\n    translation_correlation_frames: 100\n"}) {
    EXPECT_THROW(parseSlidingWindowOptions(std::string("sliding_window:\n  learned:\n") + bad, "bad.yaml"), InputError) << bad;
  }
}

// A start while moving (dynamic_initializer.h) from the tracks: no ground truth, no rest.
TEST(SlidingWindowDynamicStart, ClassicalStartsInFlight) {
  const FeatureSimulation sim(simOptions(7, 16.0));  // moving from the first sample
  SlidingWindowOptions options = test::slidingWindowSimulationOptions(sim, SlidingWindowMode::kClassical);
  RunnerInput input = test::simulationRunnerInput(sim);
  for (const InitializationMode mode : {InitializationMode::kStatic, InitializationMode::kAuto}) {
    options.initialization = mode;
    SlidingWindowEstimator estimator(options, nullptr, test::simulatedFrontend(sim));
    const RunResult run = runEstimator(estimator, input, {});
    if (mode == InitializationMode::kStatic) {
      EXPECT_TRUE(run.trajectory.empty()) << "a static start must not accept a moving platform";
      EXPECT_NE(run.diagnostics.not_started_reason.find("static start"), std::string::npos);
      continue;
    }
    ASSERT_FALSE(run.trajectory.empty()) << run.diagnostics.not_started_reason;
    EXPECT_EQ(run.diagnostics.start, "dynamic");
    EXPECT_LT(nsToSeconds(*run.diagnostics.initialized_at_ns - sim.imu().front().t_ns), 1.2);
    EXPECT_TRUE(run.diagnostics.failures.empty());
    // Aligned at the first pose in position and yaw (what a start cannot know), the end
    // of about 19 m: within 1 % (the MSCKF from the same start: 0.4 %).
    const ImuState first = sim.trueState(run.trajectory.front().t_ns);
    const Eigen::Matrix3d dR =
        first.q_W_B.toRotationMatrix() * run.trajectory.front().T_W_B.rotation().toRotationMatrix().transpose();
    const Eigen::AngleAxisd yaw(std::atan2(dR(1, 0), dR(0, 0)), Eigen::Vector3d::UnitZ());
    const Eigen::Vector3d end = first.p_W_B + yaw * (run.trajectory.back().T_W_B.translation() -
                                                     run.trajectory.front().T_W_B.translation());
    const double error = (end - sim.trueState(run.trajectory.back().t_ns).p_W_B).norm();
    EXPECT_LT(error, 0.01 * FeatureSimulation::distance(nsToSeconds(run.trajectory.front().t_ns), 16.0)) << error;
  }
}

}  // namespace
}  // namespace ssf::optimizer
