#include "ssf/evaluation/association.h"

#include <gtest/gtest.h>

#include "ssf/core/input_error.h"
#include "synthetic_trajectories.h"

namespace ssf::evaluation {
namespace {

using test::rotZ;

/// Ground truth 1 s apart needs a longer interpolation gap than the 0.25 s default.
AssociationOptions wideGap() {
  AssociationOptions options;
  options.max_interpolation_gap_s = 2.0;
  return options;
}

Trajectory twoPoseGroundTruth() {
  // t = 0 s: identity at the origin; t = 1 s: 0.8 rad about z at (2, 4, 6).
  return {{0, SE3()}, {kNsPerSecond, SE3(rotZ(0.8), Eigen::Vector3d(2, 4, 6))}};
}

TEST(Association, InterpolatesRotationBySlerpAndTranslationLinearly) {
  const Trajectory gt = twoPoseGroundTruth();
  const Trajectory est = {{250'000'000, SE3()}, {750'000'000, SE3()}};
  const Association a = associate(gt, est, wideGap());
  ASSERT_EQ(a.size(), 2u);
  // A rotation about a fixed axis interpolates linearly in angle: 0.25 * 0.8 = 0.2 rad.
  EXPECT_NEAR(so3::angle(Eigen::Quaterniond(rotZ(0.2)).conjugate() * a.T_W_B_gt[0].rotation()), 0.0, 1e-12);
  EXPECT_NEAR((a.T_W_B_gt[0].translation() - Eigen::Vector3d(0.5, 1.0, 1.5)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(so3::angle(Eigen::Quaterniond(rotZ(0.6)).conjugate() * a.T_W_B_gt[1].rotation()), 0.0, 1e-12);
  EXPECT_NEAR((a.T_W_B_gt[1].translation() - Eigen::Vector3d(1.5, 3.0, 4.5)).norm(), 0.0, 1e-12);
  EXPECT_EQ(a.est_index[1], 1u);
}

TEST(Association, SlerpAboutAGeneralAxisStaysOnTheGeodesic) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 2, 3).normalized();
  const Trajectory gt = {{0, SE3(so3::exp(0.1 * axis), Eigen::Vector3d::Zero())},
                         {kNsPerSecond, SE3(so3::exp(1.1 * axis), Eigen::Vector3d::Zero())}};
  const Trajectory est = {{400'000'000, SE3()}, {kNsPerSecond, SE3()}};
  const Association a = associate(gt, est, wideGap());
  ASSERT_EQ(a.size(), 2u);
  const Eigen::Vector3d phi = so3::log(a.T_W_B_gt[0].rotation());
  EXPECT_NEAR((phi - 0.5 * axis).norm(), 0.0, 1e-12);  // 0.1 + 0.4 * (1.1 - 0.1)
}

TEST(Association, DropsEstimatesOutsideTheGroundTruthAndAcrossLongGaps) {
  Trajectory gt = twoPoseGroundTruth();
  gt.push_back({3 * kNsPerSecond, SE3()});  // a 2 s gap after t = 1 s
  const Trajectory est = {{-500'000'000, SE3()}, {500'000'000, SE3()}, {1'000'000'000, SE3()},
                          {2'000'000'000, SE3()}, {3'005'000'000, SE3()}, {3'500'000'000, SE3()}};
  AssociationOptions options;
  options.max_interpolation_gap_s = 1.5;
  const Association a = associate(gt, est, options);
  // -0.5 s: before; 2 s: inside the 2 s gap; 3.005 s: 5 ms after the end (within 10 ms); 3.5 s: after.
  ASSERT_EQ(a.size(), 3u);
  EXPECT_EQ(a.est_index[0], 1u);
  EXPECT_EQ(a.est_index[1], 2u);
  EXPECT_EQ(a.est_index[2], 4u);
}

TEST(Association, NearestModeTakesTheClosestSampleWithinTolerance) {
  const Trajectory gt = twoPoseGroundTruth();
  const Trajectory est = {{8'000'000, SE3()}, {500'000'000, SE3()}, {995'000'000, SE3()}};
  AssociationOptions options;
  options.interpolate = false;
  const Association a = associate(gt, est, options);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_NEAR(a.T_W_B_gt[0].translation().norm(), 0.0, 1e-15);
  EXPECT_NEAR((a.T_W_B_gt[1].translation() - Eigen::Vector3d(2, 4, 6)).norm(), 0.0, 1e-15);
}

TEST(Association, TimeOffsetIsAddedToTheEstimate) {
  const Trajectory gt = twoPoseGroundTruth();
  const Trajectory est = {{10 * kNsPerSecond, SE3()}, {10 * kNsPerSecond + 500'000'000, SE3()}};
  AssociationOptions options = wideGap();
  options.estimate_time_offset_ns = -10'000'000'000;
  const Association a = associate(gt, est, options);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_NEAR((a.T_W_B_gt[1].translation() - Eigen::Vector3d(1, 2, 3)).norm(), 0.0, 1e-12);
}

TEST(Association, NoOverlapNamesBothRangesAndTheUnit) {
  const Trajectory gt = twoPoseGroundTruth();
  const Trajectory est = {{5 * kNsPerSecond, SE3()}, {6 * kNsPerSecond, SE3()}};
  try {
    associate(gt, est, wideGap(), {"gt.txt", "seconds (TUM)"}, {"est.txt", "seconds (TUM)"});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "est.txt");
    EXPECT_EQ(e.field(), "timestamp");
    const std::string message = e.what();
    EXPECT_NE(message.find("'gt.txt' covers [0.000000, 1.000000] s (2 poses)"), std::string::npos) << message;
    EXPECT_NE(message.find("'est.txt' covers [5.000000, 6.000000] s (2 poses)"), std::string::npos) << message;
    EXPECT_NE(message.find("seconds (TUM)"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace ssf::evaluation
