#include "ssf/evaluation/relative_error.h"

#include <cmath>

#include <gtest/gtest.h>

#include "ssf/evaluation/statistics.h"
#include "synthetic_trajectories.h"

namespace ssf::evaluation {
namespace {

constexpr double kDeg = 180.0 / M_PI;

// Hand example: ground truth at x = 0, 1, 2, 3, 4 m (no rotation); estimate at
// x = 0, 1.1, 2.1, 3.3, 4.2 with the pose at x = 3.3 yawed by 0.1 rad.
std::vector<SE3> handGroundTruth() { return test::straightLine(5, 1.0); }
std::vector<SE3> handEstimate() {
  std::vector<SE3> est;
  for (const double x : {0.0, 1.1, 2.1, 3.3, 4.2}) est.emplace_back(Eigen::Matrix3d::Identity(), Eigen::Vector3d(x, 0, 0));
  est[3] = SE3(test::rotZ(0.1), est[3].translation());
  return est;
}

// Per-pair errors by hand, E = dGT^-1 dEST:
//  (0,1): dEST = (I, 1.1) -> |t| = 0.1, angle 0
//  (1,2): dEST = (I, 1.0) -> 0, 0
//  (2,3): dEST = (Rz(.1), 1.2 e_x) -> |t| = 0.2, angle 0.1 rad
//  (3,4): dEST = (Rz(-.1), Rz(-.1) 0.9 e_x) -> t = 0.9 (cos .1, -sin .1) - e_x,
//         |t| = sqrt(0.81 + 1 - 1.8 cos 0.1), angle 0.1 rad
const double kE34 = std::sqrt(1.81 - 1.8 * std::cos(0.1));

TEST(RelativeError, PerFramePaperMetricMatchesHandComputation) {
  const PoseErrorSeries e = relativeErrors(handGroundTruth(), handEstimate(), consecutivePairs(5));
  ASSERT_EQ(e.translation_m.size(), 4u);
  const double expected_t[] = {0.1, 0.0, 0.2, kE34};
  const double expected_r[] = {0.0, 0.0, 0.1 * kDeg, 0.1 * kDeg};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(e.translation_m[i], expected_t[i], 1e-12) << i;
    EXPECT_NEAR(e.rotation_deg[i], expected_r[i], 1e-10) << i;
  }
  const ErrorStatistics t = computeStatistics(e.translation_m);
  const ErrorStatistics r = computeStatistics(e.rotation_deg);
  EXPECT_NEAR(t.mean, (0.1 + 0.0 + 0.2 + kE34) / 4.0, 1e-12);  // MAE [m]
  EXPECT_NEAR(t.rmse, std::sqrt((0.01 + 0.04 + kE34 * kE34) / 4.0), 1e-12);
  EXPECT_NEAR(r.mean, 0.2 * kDeg / 4.0, 1e-10);  // MAE [deg]
  EXPECT_NEAR(kE34, 0.1378133, 1e-6);  // the closed form, evaluated by hand
}

TEST(RelativeError, EvoConsecutivePathPairsStartAtTheFirstPoseReachingDelta) {
  // evo records an index each time the accumulated path reaches delta, none at pose 0.
  const IndexPairs pairs = pairsByPath(handGroundTruth(), 1.0, false, 0.0);
  ASSERT_EQ(pairs.size(), 3u);
  EXPECT_EQ(pairs[0], std::make_pair(std::size_t{1}, std::size_t{2}));
  EXPECT_EQ(pairs[2], std::make_pair(std::size_t{3}, std::size_t{4}));
  const PoseErrorSeries e = relativeErrors(handGroundTruth(), handEstimate(), pairs);
  EXPECT_NEAR(e.translation_m[0], 0.0, 1e-12);
  EXPECT_NEAR(e.translation_m[1], 0.2, 1e-12);
  EXPECT_NEAR(e.translation_m[2], kE34, 1e-12);
  EXPECT_NEAR(computeStatistics(e.translation_m).rmse, std::sqrt((0.04 + kE34 * kE34) / 3.0), 1e-12);
  // delta 2 m: indices 2, 4 -> one pair (2, 4): dEST = (I, 2.1) -> 0.1.
  const IndexPairs two = pairsByPath(handGroundTruth(), 2.0, false, 0.0);
  ASSERT_EQ(two.size(), 1u);
  EXPECT_NEAR(relativeErrors(handGroundTruth(), handEstimate(), two).translation_m[0], 0.1, 1e-12);
}

TEST(RelativeError, EvoAllPairsTakeTheClosestPathLengthWithinTolerance) {
  const IndexPairs pairs = pairsByPath(handGroundTruth(), 2.0, true, 0.05);
  // From 0, 1, 2: the pose 2 m further; from 3 only 1 m is left (beyond tolerance).
  ASSERT_EQ(pairs.size(), 3u);
  EXPECT_EQ(pairs[0], std::make_pair(std::size_t{0}, std::size_t{2}));
  EXPECT_EQ(pairs[1], std::make_pair(std::size_t{1}, std::size_t{3}));
  EXPECT_EQ(pairs[2], std::make_pair(std::size_t{2}, std::size_t{4}));
  const PoseErrorSeries e = relativeErrors(handGroundTruth(), handEstimate(), pairs);
  // (0,2): 2.1 - 2 = 0.1; (1,3): dEST = (Rz .1, 2.2 e_x) -> 0.2; (2,4): 2.1 - 2 = 0.1.
  EXPECT_NEAR(e.translation_m[0], 0.1, 1e-12);
  EXPECT_NEAR(e.translation_m[1], 0.2, 1e-12);
  EXPECT_NEAR(e.translation_m[2], 0.1, 1e-12);
  EXPECT_NEAR(e.rotation_deg[1], 0.1 * kDeg, 1e-10);
  EXPECT_NEAR(e.rotation_deg[2], 0.0, 1e-10);
}

TEST(RelativeError, InvariantToARigidTransformOfTheEstimate) {
  const std::vector<SE3> gt = handGroundTruth();
  const SE3 A(test::rotZ(1.0), Eigen::Vector3d(3, 2, 1));
  std::vector<SE3> moved;
  for (const auto& T : handEstimate()) moved.push_back(A * T);
  const PoseErrorSeries a = relativeErrors(gt, handEstimate(), consecutivePairs(5));
  const PoseErrorSeries b = relativeErrors(gt, moved, consecutivePairs(5));
  for (std::size_t i = 0; i < a.translation_m.size(); ++i) EXPECT_NEAR(a.translation_m[i], b.translation_m[i], 1e-12);
}

}  // namespace
}  // namespace ssf::evaluation
