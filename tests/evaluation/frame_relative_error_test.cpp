// The per-frame relative pose error at camera frame times (frame_relative_error.h):
// hand-derived errors, missing frames counted (not bridged), td applied to the ground
// truth, and agreement with evaluate()'s frame_to_frame metric when nothing is missing.
#include "ssf/evaluation/frame_relative_error.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "ssf/evaluation/evaluate.h"
#include "synthetic_trajectories.h"

namespace ssf::evaluation {
namespace {

constexpr double kDeg = 180.0 / M_PI;
constexpr TimestampNs kSecond = 1'000'000'000;

Eigen::Quaterniond quat(const Eigen::Matrix3d& R) { return Eigen::Quaterniond(R); }

TEST(FrameRelativeError, ErrorsOfOnePair) {
  EXPECT_NEAR(relativeTranslationError({1, 0, 0}, {1, 0.3, 0.4}), 0.5, 1e-15);
  // Same axis: 10 deg vs 4 deg about z -> 6 deg.
  EXPECT_NEAR(relativeRotationErrorDeg(quat(test::rotZ(10 / kDeg)), quat(test::rotZ(4 / kDeg))), 6.0, 1e-12);
  // Quarter turn about x against none.
  EXPECT_NEAR(relativeRotationErrorDeg(Eigen::Quaterniond::Identity(), quat(test::rotX(M_PI / 2))), 90.0, 1e-12);
  // angle(R_est^T R_gt) for a sign-flipped quaternion of the same rotation is 0.
  const Eigen::Quaterniond q = quat(test::rotZ(0.3));
  EXPECT_NEAR(relativeRotationErrorDeg(q, Eigen::Quaterniond(-q.w(), -q.x(), -q.y(), -q.z())), 0.0, 1e-9);
}

TEST(FrameRelativeError, RelativeMotionIsInThePreviousBodyFrame) {
  // B1 sits at (1, 1, 0) yawed +90 deg (its x axis is world +y, its y axis world -x).
  // Moving to (0, 1, 0) with the same heading is a step along world -x = body +y.
  const std::vector<std::optional<SE3>> poses = {SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(1, 0, 0)),
                                                 SE3(test::rotZ(M_PI / 2), Eigen::Vector3d(1, 1, 0)),
                                                 SE3(test::rotZ(M_PI / 2), Eigen::Vector3d(0, 1, 0)), std::nullopt,
                                                 SE3()};
  const auto rel = consecutiveRelativePoses(poses);
  ASSERT_EQ(rel.size(), 4u);
  ASSERT_TRUE(rel[0] && rel[1]);
  EXPECT_NEAR((rel[0]->translation() - Eigen::Vector3d(0, 1, 0)).norm(), 0.0, 1e-12);  // world +y = body0 +y
  EXPECT_NEAR(so3::angle(rel[0]->rotation()), M_PI / 2, 1e-12);
  EXPECT_NEAR((rel[1]->translation() - Eigen::Vector3d(0, 1, 0)).norm(), 0.0, 1e-12);  // body1 +y
  EXPECT_NEAR(so3::angle(rel[1]->rotation()), 0.0, 1e-12);
  EXPECT_FALSE(rel[2]);  // either end absent -> no relative pose
  EXPECT_FALSE(rel[3]);
  EXPECT_TRUE(consecutiveRelativePoses({SE3()}).empty());
}

// Ground truth along x at 100 Hz; frames at 1 Hz; the estimate lacks frame 3.
Trajectory lineGroundTruth(double seconds) {
  Trajectory gt;
  for (TimestampNs t = 0; t <= static_cast<TimestampNs>(seconds * 100) ; ++t) {
    const double s = static_cast<double>(t) / 100.0;
    gt.push_back({t * kSecond / 100, SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(s, 0, 0))});
  }
  return gt;
}

TEST(FrameRelativeError, MissingFramesAreCountedNotBridged) {
  const Trajectory gt = lineGroundTruth(5.0);
  const std::vector<TimestampNs> frames = {0, kSecond, 2 * kSecond, 3 * kSecond, 4 * kSecond, 5 * kSecond};
  Trajectory est;
  const double x[] = {0.0, 1.1, 2.1, 0.0, 4.0, 5.3};
  for (int k : {0, 1, 2, 4, 5}) {
    const Eigen::Matrix3d R = k == 5 ? test::rotZ(2.0 / kDeg) : Eigen::Matrix3d::Identity();
    est.push_back({frames[k], SE3(R, Eigen::Vector3d(x[k], 0, 0))});
  }
  const FrameRelativeErrors e = frameRelativeErrors(gt, est, frames);
  // Pairs (0,1) (1,2) (2,3) (3,4) (4,5): the two touching frame 3 are missing.
  EXPECT_EQ(e.summary.pairs, 5u);
  EXPECT_EQ(e.summary.missing_translation, 2u);
  EXPECT_EQ(e.summary.missing_rotation, 2u);
  ASSERT_EQ(e.translation_m.size(), 5u);
  EXPECT_FALSE(e.translation_m[2]);
  EXPECT_FALSE(e.translation_m[3]);
  // Relative x: 1.1, 1.0, 1.3 against 1 -> 0.1, 0, 0.3 m; rotation 0, 0, 2 deg.
  EXPECT_EQ(e.summary.translation_m.count, 3u);
  EXPECT_NEAR(e.summary.translation_m.mean, 0.4 / 3.0, 1e-12);
  EXPECT_NEAR(e.summary.translation_m.rmse, std::sqrt(0.1 / 3.0), 1e-12);
  EXPECT_NEAR(e.summary.translation_m.median, 0.1, 1e-12);
  EXPECT_NEAR(e.summary.rotation_deg.mean, 2.0 / 3.0, 1e-10);
  EXPECT_NEAR(e.summary.rotation_deg.median, 0.0, 1e-10);
  // The pair-based metric of evaluate() bridges the gap with a (2,4) pair instead:
  // relative x 1.9 against 2 -> 0.1 m, so its four pairs average (0.1 + 0 + 0.1 + 0.3) / 4.
  EvaluationOptions options;
  options.alignment = AlignmentMethod::kNone;
  const auto evaluation = evaluate(gt, est, options);  // find() points into it: keep it alive
  const Metric* f2f = evaluation.find("frame_to_frame");
  ASSERT_NE(f2f, nullptr);
  EXPECT_EQ(f2f->translation_stats.count, 4u);
  EXPECT_NEAR(f2f->translation_stats.mean, 0.5 / 4.0, 1e-12);
}

TEST(FrameRelativeError, GroundTruthIsTakenAtCameraTimePlusTd) {
  // Accelerating along x on the IMU clock: x(t_imu) = (t_imu - td)^2, td = 0.25 s, so
  // frame k (camera time k s) is at x = k^2 and its pair (k-1, k) moved 2k - 1 m.
  const TimestampNs td = kSecond / 4;
  Trajectory gt;
  for (TimestampNs i = 0; i <= 600; ++i) {
    const TimestampNs t = i * kSecond / 100;
    const double s = static_cast<double>(t - td) / kSecond;
    gt.push_back({t, SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(s * s, 0, 0))});
  }
  std::vector<TimestampNs> frames;
  Trajectory est;
  for (int k = 1; k <= 5; ++k) {
    frames.push_back(k * kSecond);
    est.push_back({k * kSecond, SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(k * k, 0, 0))});
  }
  FrameErrorOptions options;
  options.time_offset_ns = td;
  const FrameRelativeErrors with_td = frameRelativeErrors(gt, est, frames, options);
  EXPECT_EQ(with_td.summary.pairs, 4u);
  EXPECT_EQ(with_td.summary.missing_translation, 0u);
  EXPECT_NEAR(with_td.summary.translation_m.max, 0.0, 1e-9);
  // Ignoring td reads x = (k - 0.25)^2: pair motion 2k - 1.5, 0.5 m off per pair.
  const FrameRelativeErrors without = frameRelativeErrors(gt, est, frames);
  EXPECT_NEAR(without.summary.translation_m.mean, 0.5, 1e-9);
}

TEST(FrameRelativeError, AgreesWithEvaluateWhenNothingIsMissing) {
  const std::vector<SE3> truth = test::wigglyTrajectory(80);
  Trajectory gt, est;
  std::vector<TimestampNs> frames;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const TimestampNs t = static_cast<TimestampNs>(k) * kSecond / 10;
    gt.push_back({t, truth[k]});
    // A smooth, non-rigid error so every pair has a different one.
    const double a = 0.01 * static_cast<double>(k);
    const SE3 noise(so3::exp(Eigen::Vector3d(0.02 * std::sin(a * 7), 0.01 * std::cos(a * 3), a)),
                    Eigen::Vector3d(0.05 * std::sin(a * 5), 0.03 * a, -0.02 * std::cos(a * 11)));
    est.push_back({t, truth[k] * noise});
    frames.push_back(t);
  }
  const FrameRelativeErrors e = frameRelativeErrors(gt, est, frames);
  EvaluationOptions options;
  options.alignment = AlignmentMethod::kNone;
  const auto evaluation = evaluate(gt, est, options);  // find() points into it: keep it alive
  const Metric* f2f = evaluation.find("frame_to_frame");
  ASSERT_NE(f2f, nullptr);
  ASSERT_EQ(e.summary.translation_m.count, f2f->translation_stats.count);
  EXPECT_GT(e.summary.translation_m.mean, 1e-3);  // not trivially zero
  EXPECT_NEAR(e.summary.translation_m.mean, f2f->translation_stats.mean, 1e-12);
  EXPECT_NEAR(e.summary.translation_m.rmse, f2f->translation_stats.rmse, 1e-12);
  EXPECT_NEAR(e.summary.rotation_deg.mean, f2f->rotation_stats.mean, 1e-9);
  EXPECT_NEAR(e.summary.rotation_deg.median, f2f->rotation_stats.median, 1e-9);
}

TEST(FrameRelativeError, PairsWithoutGroundTruthAreNotSamples) {
  const Trajectory gt = lineGroundTruth(2.0);  // covers 0 .. 2 s only
  const std::vector<TimestampNs> frames = {0, kSecond, 2 * kSecond, 3 * kSecond};
  Trajectory est;
  for (int k = 0; k < 4; ++k) est.push_back({frames[k], SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(k, 0, 0))});
  const FrameRelativeErrors e = frameRelativeErrors(gt, est, frames);
  EXPECT_EQ(e.summary.pairs, 2u);
  EXPECT_EQ(e.summary.missing_translation, 0u);
  EXPECT_EQ(e.frame_index, (std::vector<std::size_t>{1, 2}));
}

TEST(FrameRelativeError, ScoringChecksLengthsAndParts) {
  const std::vector<std::optional<SE3>> truth = {SE3(), SE3()};
  EXPECT_THROW(scoreRelativeMotions(truth, std::vector<RelativeMotionEstimate>(1)), std::invalid_argument);
  // A rotation-only source: translation not estimated (no count), rotation scored.
  std::vector<RelativeMotionEstimate> rotation_only(2);
  rotation_only[0].q_prev_curr = quat(test::rotZ(3.0 / kDeg));
  const FrameRelativeErrors e = scoreRelativeMotions(truth, rotation_only, false, true);
  EXPECT_FALSE(e.summary.has_translation);
  EXPECT_EQ(e.summary.translation_m.count, 0u);
  EXPECT_EQ(e.summary.missing_translation, 0u);
  EXPECT_EQ(e.summary.missing_rotation, 1u);
  EXPECT_NEAR(e.summary.rotation_deg.mean, 3.0, 1e-10);
}

}  // namespace
}  // namespace ssf::evaluation
