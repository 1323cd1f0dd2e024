#include "ssf/evaluation/kitti_odometry.h"

#include <cmath>

#include <gtest/gtest.h>

#include "synthetic_trajectories.h"

namespace ssf::evaluation {
namespace {

// Ground truth: 1001 poses 1 m apart along x (a 1 km straight line), KITTI's 10-frame
// step and 100..800 m lengths. dist[i] = i exactly (in float too), and the devkit's
// last frame is the first with dist > dist[first] + L, i.e. last = first + L + 1: every
// segment spans n = L + 1 metres of ground truth while dividing by the nominal L.
constexpr std::size_t kPoses = 1001;
const std::vector<double> kLengths = {100, 200, 300, 400, 500, 600, 700, 800};

/// Segments of length L that fit: starts 0, 10, ... with first + L + 1 <= 1000.
std::size_t segmentCount(double L) { return static_cast<std::size_t>((kPoses - 2 - static_cast<std::size_t>(L)) / 10) + 1; }

TEST(KittiOdometry, OnePercentScaleErrorOnAStraightKilometre) {
  const std::vector<SE3> gt = test::straightLine(kPoses, 1.0);
  const std::vector<SE3> est = test::straightLine(kPoses, 1.01);
  const KittiResult r = kittiOdometryErrors(gt, est);
  // pose_error = (I, -0.01 n e_x): t_err = 0.01 (L + 1) / L, r_err = 0.
  double t_sum = 0.0;
  std::size_t count = 0;
  for (const double L : kLengths) {
    t_sum += static_cast<double>(segmentCount(L)) * 0.01 * (L + 1.0) / L;
    count += segmentCount(L);
  }
  ASSERT_EQ(r.segments.size(), count);
  EXPECT_NEAR(r.t_rel_percent, 100.0 * t_sum / static_cast<double>(count), 1e-9);
  EXPECT_NEAR(r.r_rel_deg_per_100m, 0.0, 1e-9);
  ASSERT_EQ(r.per_length.size(), kLengths.size());
  EXPECT_NEAR(r.per_length[0].t_rel_percent, 1.0 * 101.0 / 100.0, 1e-9);
  EXPECT_EQ(r.per_length[7].segment_count, segmentCount(800));
  EXPECT_EQ(r.segments.front().last_frame, 101u);
}

TEST(KittiOdometry, ConstantYawRateErrorGivesTheClosedFormErrors) {
  // The estimate turns eps rad per frame more than the ground truth while stepping 1 m
  // forward in its own heading: R_k = Rz(k eps), p_k = sum_{m<k} Rz(m eps) e_x.
  const double eps = 0.001;
  const std::vector<SE3> gt = test::straightLine(kPoses, 1.0);
  std::vector<SE3> est;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < kPoses; ++k) {
    est.emplace_back(test::rotZ(eps * static_cast<double>(k)), p);
    p += test::rotZ(eps * static_cast<double>(k)) * Eigen::Vector3d::UnitX();
  }
  const KittiResult r = kittiOdometryErrors(gt, est);
  // Over n = L + 1 frames: rotation error n eps; translation error |n e_x - S| with
  // S = sum_{m=0}^{n-1} (cos m eps, sin m eps) = sin(n eps / 2) / sin(eps / 2) (cos((n-1) eps / 2), sin((n-1) eps / 2)).
  double t_sum = 0.0;
  double r_sum = 0.0;
  std::size_t count = 0;
  for (const double L : kLengths) {
    const double n = L + 1.0;
    const double k = std::sin(n * eps / 2.0) / std::sin(eps / 2.0);
    const double sx = k * std::cos((n - 1.0) * eps / 2.0);
    const double sy = k * std::sin((n - 1.0) * eps / 2.0);
    const double N = static_cast<double>(segmentCount(L));
    t_sum += N * std::hypot(n - sx, sy) / L;
    r_sum += N * n * eps / L;
    count += segmentCount(L);
  }
  ASSERT_EQ(r.segments.size(), count);
  EXPECT_NEAR(r.t_rel_percent, 100.0 * t_sum / static_cast<double>(count), 1e-8);
  EXPECT_NEAR(r.r_rel_deg_per_100m, 100.0 * 180.0 / M_PI * r_sum / static_cast<double>(count), 1e-8);
  // Sanity on the size: 0.001 rad/m is 5.73 deg/100 m (plus the devkit's (L+1)/L).
  EXPECT_NEAR(r.r_rel_deg_per_100m, 5.73, 0.05);
}

TEST(KittiOdometry, ShortSequenceNeedsShorterSegmentLengths) {
  const std::vector<SE3> gt = test::straightLine(60, 1.0);  // 59 m
  const KittiResult r = kittiOdometryErrors(gt, gt);
  EXPECT_TRUE(r.segments.empty());
  EXPECT_TRUE(std::isnan(r.t_rel_percent));
  KittiOptions options;
  options.segment_lengths_m = {10, 20};
  options.step_frames = 5;
  const KittiResult short_r = kittiOdometryErrors(gt, gt, options);
  // starts 0, 5, ..., 45 for 10 m (first + 11 <= 59), 0..35 for 20 m.
  EXPECT_EQ(short_r.segments.size(), 10u + 8u);
  EXPECT_NEAR(short_r.t_rel_percent, 0.0, 1e-12);
}

TEST(KittiOdometry, InvariantToARigidTransformOfTheEstimate) {
  const std::vector<SE3> gt = test::wigglyTrajectory(400);
  std::vector<SE3> est;
  const SE3 A(so3::exp(Eigen::Vector3d(0.2, 0.4, -1.0)), Eigen::Vector3d(5, 6, 7));
  for (std::size_t i = 0; i < gt.size(); ++i) {
    const SE3 noise = SE3::exp((Vector6d() << 0.01 * std::sin(i), 0.0, 0.0, 0.0, 0.001 * std::cos(i), 0.0).finished());
    est.push_back(gt[i] * noise);
  }
  std::vector<SE3> moved;
  for (const auto& T : est) moved.push_back(A * T);
  KittiOptions options;
  options.segment_lengths_m = {2, 4, 8};
  const KittiResult a = kittiOdometryErrors(gt, est, options);
  const KittiResult b = kittiOdometryErrors(gt, moved, options);
  ASSERT_FALSE(a.segments.empty());
  EXPECT_GT(a.t_rel_percent, 0.0);
  EXPECT_NEAR(a.t_rel_percent, b.t_rel_percent, 1e-9);
  EXPECT_NEAR(a.r_rel_deg_per_100m, b.r_rel_deg_per_100m, 1e-9);
}

}  // namespace
}  // namespace ssf::evaluation
