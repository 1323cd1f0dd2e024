// The Fail rules (ssf/experiment/fail_rules.h) exactly at and just past each limit:
// pose coverage, ATE over the path (at least 1 m of path), resets per minute (one always
// allowed in a shorter sequence), and "degraded" for a run that reset within the rate.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ssf/experiment/fail_rules.h"

namespace ssf::experiment {
namespace {

/// A run that passes every default rule: full coverage, 1 m ATE over 10 m, no reset in 20 s.
RunScores passing() {
  RunScores s;
  s.pose_coverage = 1.0;
  s.ate_rmse_m = 1.0;
  s.path_length_m = 10.0;
  s.resets = 0;
  s.span_s = 20.0;
  return s;
}

double justBelow(double x) { return std::nextafter(x, -std::numeric_limits<double>::infinity()); }
double justAbove(double x) { return std::nextafter(x, std::numeric_limits<double>::infinity()); }

TEST(FailRules, PoseCoverageAtAndBelowTheMinimum) {
  const FailureCriteria failure;  // 0.9
  RunScores s = passing();
  s.pose_coverage = 0.9;
  EXPECT_EQ(judgeRun(s, failure).status, RunStatus::kOk);
  s.pose_coverage = justBelow(0.9);
  const Verdict lost = judgeRun(s, failure);
  EXPECT_EQ(lost.status, RunStatus::kFail);
  EXPECT_EQ(lost.reason, "lost track: poses for 90 % of the frames");  // rounded
  s.pose_coverage = 0.454;
  EXPECT_EQ(judgeRun(s, failure).reason, "lost track: poses for 45 % of the frames");
}

TEST(FailRules, AteOverPathAtAndPastTheLimit) {
  const FailureCriteria failure;  // 0.5 of the path
  RunScores s = passing();
  s.ate_rmse_m = 5.0;  // 0.5 x 10 m
  EXPECT_EQ(judgeRun(s, failure).status, RunStatus::kOk);
  s.ate_rmse_m = justAbove(5.0);
  const Verdict diverged = judgeRun(s, failure);
  EXPECT_EQ(diverged.status, RunStatus::kFail);
  EXPECT_EQ(diverged.reason, "diverged: ATE RMSE 5.00 m over a 10.0 m path");
  // A path shorter than 1 m is taken as 1 m: 0.5 m of ATE is allowed on a 0.2 m path.
  s.path_length_m = 0.2;
  s.ate_rmse_m = 0.5;
  EXPECT_EQ(judgeRun(s, failure).status, RunStatus::kOk);
  s.ate_rmse_m = justAbove(0.5);
  EXPECT_EQ(judgeRun(s, failure).reason, "diverged: ATE RMSE 0.50 m over a 0.2 m path");
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    s.ate_rmse_m = bad;
    EXPECT_EQ(judgeRun(s, failure).status, RunStatus::kFail);
  }
}

TEST(FailRules, ResetsPerMinuteAtAndPastTheRate) {
  FailureCriteria failure;  // at most 1 per minute, one always allowed
  RunScores s = passing();  // 20 s
  s.resets = 1;
  EXPECT_EQ(judgeRun(s, failure).status, RunStatus::kDegraded);
  EXPECT_EQ(judgeRun(s, failure).reason, "");
  s.resets = 2;
  EXPECT_EQ(judgeRun(s, failure).status, RunStatus::kFail);
  EXPECT_EQ(judgeRun(s, failure).reason, "re-initialized 2 times in 20.0 s (more than 1 per minute)");
  s.span_s = 180.0;  // 3 minutes: 3 allowed
  s.resets = 3;
  EXPECT_EQ(judgeRun(s, failure).status, RunStatus::kDegraded);
  s.resets = 4;
  EXPECT_EQ(judgeRun(s, failure).reason, "re-initialized 4 times in 180.0 s (more than 1 per minute)");
  failure.max_resets_per_minute = 2.0;
  s.span_s = 90.0;  // 2 per minute over 1.5 minutes: exactly 3
  s.resets = 3;
  EXPECT_EQ(judgeRun(s, failure).status, RunStatus::kDegraded);
  s.resets = 4;
  EXPECT_EQ(judgeRun(s, failure).status, RunStatus::kFail);
  failure.max_resets_per_minute = 0.0;  // any reset fails, however long the run
  s.span_s = 600.0;
  s.resets = 1;
  EXPECT_EQ(judgeRun(s, failure).reason, "re-initialized 1 times in 600.0 s (more than 0 per minute)");
  s.resets = 0;
  EXPECT_EQ(judgeRun(s, failure).status, RunStatus::kOk);
}

TEST(FailRules, TheEstimatorsReasonsFollowAResetFailure) {
  RunScores s = passing();
  s.resets = 5;
  s.reset_reasons = "too few features; IMU gap";
  EXPECT_EQ(judgeRun(s, FailureCriteria{}).reason,
            "re-initialized 5 times in 20.0 s (more than 1 per minute): too few features; IMU gap");
}

TEST(FailRules, TheFirstBrokenRuleIsTheReason) {
  RunScores s = passing();
  s.pose_coverage = 0.5;
  s.ate_rmse_m = 100.0;
  s.resets = 9;
  EXPECT_EQ(judgeRun(s, FailureCriteria{}).reason, "lost track: poses for 50 % of the frames");
  s.pose_coverage = 1.0;
  EXPECT_EQ(judgeRun(s, FailureCriteria{}).reason, "diverged: ATE RMSE 100.00 m over a 10.0 m path");
}

TEST(FailRules, ResetFailureAlone) {
  const FailureCriteria failure;
  EXPECT_EQ(resetFailure(0, 20.0, failure), "");
  EXPECT_EQ(resetFailure(1, 20.0, failure), "");  // degraded, not Fail
  EXPECT_EQ(resetFailure(2, 20.0, failure), "re-initialized 2 times in 20.0 s (more than 1 per minute)");
  EXPECT_EQ(resetFailure(3, 180.0, failure), "");
  EXPECT_NE(resetFailure(4, 180.0, failure), "");
}

}  // namespace
}  // namespace ssf::experiment
