// motion_bias.h: known systematic errors built into an estimate must come back out of
// the fits exactly, and an exact estimate must show none.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "ssf/core/so3.h"
#include "ssf/evaluation/motion_bias.h"

namespace ssf::evaluation {
namespace {

constexpr double kDeg = M_PI / 180.0;

/// A drive on the plane: each step turns by a varying angle about z and moves forward a
/// varying distance; the estimate turns by (1 + heading_slope) x the turn +
/// heading_offset_deg and moves step_gain x the distance + step_offset_m. A roll wobble,
/// the same in both, must not leak into the vertical turn.
void drive(double heading_slope, double heading_offset_deg, double step_gain, double step_offset_m,
           std::vector<SE3>& gt, std::vector<SE3>& est) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> turn(-3.0, 3.0), step(0.2, 1.5), wobble(-0.02, 0.02);
  double yaw_gt = 0.3, yaw_est = 0.3;
  Eigen::Vector3d p_gt(1, 2, 0), p_est(1, 2, 0);
  auto pose = [&](double yaw, const Eigen::Vector3d& p, double roll) {
    return SE3(so3::expQuat(Eigen::Vector3d(0, 0, yaw)) * so3::expQuat(Eigen::Vector3d(roll, 0, 0)), p);
  };
  gt = {pose(yaw_gt, p_gt, 0.0)};
  est = {pose(yaw_est, p_est, 0.0)};
  for (int k = 0; k < 200; ++k) {
    const double dyaw = turn(rng) * kDeg, ds = step(rng), roll = wobble(rng);
    yaw_gt += dyaw;
    yaw_est += (1.0 + heading_slope) * dyaw + heading_offset_deg * kDeg;
    p_gt += ds * Eigen::Vector3d(std::cos(yaw_gt), std::sin(yaw_gt), 0.0);
    p_est += (step_gain * ds + step_offset_m) * Eigen::Vector3d(std::cos(yaw_est), std::sin(yaw_est), 0.0);
    gt.push_back(pose(yaw_gt, p_gt, roll));
    est.push_back(pose(yaw_est, p_est, roll));
  }
}

TEST(MotionBias, AnExactEstimateHasNoBias) {
  std::vector<SE3> gt, est;
  drive(0.0, 0.0, 1.0, 0.0, gt, est);
  const MotionBias b = motionBias(gt, est);
  EXPECT_EQ(b.pairs, 200u);
  EXPECT_NEAR(b.heading_error_mean_deg, 0.0, 1e-9);
  EXPECT_NEAR(b.heading_error_std_deg, 0.0, 1e-9);
  EXPECT_NEAR(b.heading_error_vs_truth.slope, 0.0, 1e-9);
  EXPECT_NEAR(b.step_length_ratio, 1.0, 1e-12);
  EXPECT_NEAR(b.step_length_vs_truth.slope, 1.0, 1e-9);
  EXPECT_NEAR(b.step_length_vs_truth.intercept, 0.0, 1e-9);
}

TEST(MotionBias, RecoversAnUnderestimatedTurnAConstantTurnAndAShrunkenSpeed) {
  std::vector<SE3> gt, est;
  drive(-0.45, 0.09, 0.63, 0.48, gt, est);
  const MotionBias b = motionBias(gt, est);
  ASSERT_EQ(b.pairs, 200u);
  // Roll wobble is the same in both and does not leak into the vertical turn (to 1e-4 deg).
  EXPECT_NEAR(b.heading_error_vs_truth.slope, -0.45, 1e-4);
  EXPECT_NEAR(b.heading_error_vs_truth.intercept, 0.09, 1e-4);
  EXPECT_NEAR(b.step_length_vs_truth.slope, 0.63, 1e-9);
  EXPECT_NEAR(b.step_length_vs_truth.intercept, 0.48, 1e-9);
  EXPECT_GT(b.step_length_ratio, 1.0);
}

TEST(MotionBias, LineFitByHandAndDegenerateCases) {
  const LineFit f = fitLine({0, 1, 2, 3}, {1, 3, 5, 7});
  EXPECT_DOUBLE_EQ(f.slope, 2.0);
  EXPECT_DOUBLE_EQ(f.intercept, 1.0);
  EXPECT_TRUE(std::isnan(fitLine({2, 2, 2}, {1, 2, 3}).slope));  // truth does not vary
  EXPECT_TRUE(std::isnan(motionBias({SE3()}, {SE3()}).heading_error_mean_deg));
  EXPECT_THROW(motionBias({SE3(), SE3()}, {SE3()}), std::invalid_argument);
}

}  // namespace
}  // namespace ssf::evaluation
