// Scoring one run (ssf/experiment/scoring.h) from its trajectory file against a
// straight-line ground truth: exact ATE, coverage and path, and the Fail rules applied
// to what was measured (coverage, ATE over path, resets with the estimator's reasons).
#include <gtest/gtest.h>

#include "ssf/datasets/trajectory.h"
#include "ssf/experiment/scoring.h"
#include "synthetic_grid.h"
#include "test_data.h"

namespace ssf::experiment {
namespace {

constexpr std::size_t kFrames = 101;  // 10 s at 10 Hz, 10 m at 1 m/s

class ScoringTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dataset_ = test::preparedDataset("straight", kFrames);
    ground_truth_ = groundTruthTrajectory(*dataset_.sequence);
    experiment_.evaluation.alignment = evaluation::AlignmentMethod::kNone;  // keep the offset
    experiment_.evaluation.kitti.segment_lengths_m = {5.0};
    experiment_.evaluation.rpe.deltas_m = {1.0};
    run_.frames = kFrames;
    run_.seed = 1;
    run_.dir = ssf::test::makeTempDir("scoring");
    record_.ok = true;
    record_.diagnostics = {{"failures", 0}, {"failure_events", nlohmann::json::array()}};
  }

  /// The first `poses` frames' true poses moved sideways by `offset_y` m.
  void writeEstimate(std::size_t poses, double offset_y) const {
    Trajectory estimate;
    for (std::size_t i = 0; i < poses; ++i) {
      const TimestampNs t = dataset_.sequence->cameras.front().frames[i].t_ns;
      estimate.push_back({t, SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(nsToSeconds(t - test::kStartNs), offset_y, 0))});
    }
    writeTrajectory(estimate, run_.dir / "trajectory.tum", TrajectoryFormat::kTum);
  }

  report::ComparisonRun score(bool figures = false) const {
    return scoreRun(run_, record_, experiment_, dataset_, ground_truth_, figures);
  }

  PreparedDataset dataset_;
  Trajectory ground_truth_;
  Experiment experiment_;
  RunSpec run_;
  RunRecord record_;
};

TEST_F(ScoringTest, MeasuresAConstantOffsetExactly) {
  writeEstimate(kFrames, 0.3);
  const report::ComparisonRun r = score(true);
  EXPECT_TRUE(r.ok) << r.reason;
  EXPECT_EQ(r.reason, "");
  EXPECT_NEAR(r.ate_rmse_m, 0.3, 1e-9);
  EXPECT_NEAR(r.t_mae_m, 0.0, 1e-9);  // the relative motions are exact
  EXPECT_NEAR(r.r_mae_deg, 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(r.pose_coverage, 1.0);
  EXPECT_NEAR(r.path_length_m, 10.0, 1e-9);
  EXPECT_EQ(r.resets, 0u);
  ASSERT_TRUE(r.figures.has_value());
  EXPECT_EQ(r.figures->p_W_gt.size(), kFrames);
  EXPECT_NEAR(r.figures->p_W_est.back().y(), 0.3, 1e-9);
  ASSERT_TRUE(r.frame_errors.has_value());
}

TEST_F(ScoringTest, PoseCoverageJustBelowAndAboveTheMinimum) {
  writeEstimate(90, 0.0);  // 90 of 101 frames: 0.891
  report::ComparisonRun r = score(true);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.reason, "lost track: poses for 89 % of the frames");
  EXPECT_DOUBLE_EQ(r.pose_coverage, 90.0 / 101.0);
  EXPECT_NEAR(r.path_length_m, 8.9, 1e-9);
  EXPECT_FALSE(r.figures.has_value());  // no figures for a Fail run
  ASSERT_TRUE(r.frame_errors.has_value());  // the per-frame table still counts it
  writeEstimate(91, 0.0);  // 0.901
  r = score();
  EXPECT_TRUE(r.ok) << r.reason;
}

TEST_F(ScoringTest, AteOverPathJustPastAndWithinTheLimit) {
  writeEstimate(kFrames, 0.3);
  experiment_.failure.max_ate_over_path = 0.029;  // 0.29 m on the 10 m path
  report::ComparisonRun r = score();
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.reason, "diverged: ATE RMSE 0.30 m over a 10.0 m path");
  experiment_.failure.max_ate_over_path = 0.031;  // 0.31 m
  r = score();
  EXPECT_TRUE(r.ok) << r.reason;
}

TEST_F(ScoringTest, ResetsFailPastTheRateWithTheEstimatorsReasons) {
  writeEstimate(kFrames, 0.0);
  record_.diagnostics["failures"] = 2;  // 2 in 10 s, one allowed
  record_.diagnostics["failure_events"] = {{{"reason", "lost features"}}, {{"reason", "lost features"}}, {{"reason", "IMU gap"}}};
  report::ComparisonRun r = score();
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.resets, 2u);
  EXPECT_EQ(r.reset_reasons, "lost features; IMU gap");
  EXPECT_EQ(r.reason, "re-initialized 2 times in 10.0 s (more than 1 per minute): lost features; IMU gap");
  record_.diagnostics["failures"] = 1;  // within the rate: ok, and degraded in the report
  r = score();
  EXPECT_TRUE(r.ok) << r.reason;
  EXPECT_EQ(r.resets, 1u);
}

TEST_F(ScoringTest, AFailedRecordKeepsItsReasonAndIsNotEvaluated) {
  record_.ok = false;
  record_.reason = "never initialized";
  record_.diagnostics = {{"failures", 3}, {"frames_textureless", 4}};
  const report::ComparisonRun r = score(true);  // no trajectory file: not even read
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.reason, "never initialized");
  EXPECT_EQ(r.resets, 3u);
  EXPECT_EQ(r.frames_textureless, 4u);
  EXPECT_FALSE(r.frame_errors.has_value());
}

TEST_F(ScoringTest, AnUnreadableTrajectoryFailsTheEvaluation) {
  const report::ComparisonRun r = score();
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.reason.rfind("evaluation failed: ", 0), 0u) << r.reason;
}

}  // namespace
}  // namespace ssf::experiment
