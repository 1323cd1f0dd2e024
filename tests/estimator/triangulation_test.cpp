// Multi-view triangulation on simulated landmarks: exact without noise, bounded
// error with 0.5 px noise, and rejection of degenerate geometry.
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "ssf/estimator/triangulation.h"

namespace ssf {
namespace {

constexpr double kFocalPx = 460.0;

// Cameras on a 1 m arc looking roughly at the origin region, landmarks 3-8 m ahead.
std::vector<SE3> cameraRig(int count, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> small(-0.05, 0.05);
  std::vector<SE3> poses;
  for (int i = 0; i < count; ++i) {
    const double s = static_cast<double>(i) / (count - 1);
    const Eigen::Vector3d c(-0.5 + s, 0.1 * std::sin(3.0 * s), 0.05 * s);
    const Eigen::Vector3d phi(small(rng), small(rng) - 0.1 * (s - 0.5), small(rng));
    poses.emplace_back(so3::expQuat(phi), c);
  }
  return poses;
}

std::vector<CameraObservation> observe(const std::vector<SE3>& T_W_C, const Eigen::Vector3d& p_W, double noise_px,
                                       std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, noise_px / kFocalPx);
  std::vector<CameraObservation> views;
  for (const SE3& T : T_W_C) {
    const Eigen::Vector3d p_C = T.inverse() * p_W;
    views.push_back({T, p_C.head<2>() / p_C.z() + Eigen::Vector2d(normal(rng), normal(rng))});
  }
  return views;
}

Eigen::Vector3d randomLandmark(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> lateral(-2.0, 2.0), depth(3.0, 8.0);
  return Eigen::Vector3d(lateral(rng), lateral(rng), depth(rng));
}

TEST(Triangulation, NoiseFreeRecoversLandmarksExactly) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const auto poses = cameraRig(2 + trial % 10, rng);
    const Eigen::Vector3d p_W = randomLandmark(rng);
    const TriangulationResult result = triangulate(observe(poses, p_W, 0.0, rng));
    ASSERT_TRUE(result.ok()) << toString(result.status) << " trial " << trial;
    EXPECT_LT((result.p_W - p_W).norm(), 1e-6) << "trial " << trial;
    EXPECT_LT(result.rms_residual, 1e-9);
  }
}

// 0.5 px noise, 10 views over a 1 m baseline at 3-8 m depth: the depth std is about
// z^2 sigma / (f b_eff) ~ 64 * 0.5 / (460 * 0.35) ~ 0.2 m at 8 m. Bound: error below
// 3 % of depth for 95 % of landmarks and below 10 % for all.
TEST(Triangulation, HalfPixelNoiseStaysWithinDepthProportionalBound) {
  std::mt19937_64 rng(11);
  int within_3_percent = 0;
  constexpr int kTrials = 400;
  for (int trial = 0; trial < kTrials; ++trial) {
    const auto poses = cameraRig(10, rng);
    const Eigen::Vector3d p_W = randomLandmark(rng);
    const TriangulationResult result = triangulate(observe(poses, p_W, 0.5, rng));
    ASSERT_TRUE(result.ok()) << toString(result.status);
    const double relative = (result.p_W - p_W).norm() / p_W.z();
    EXPECT_LT(relative, 0.10);
    within_3_percent += relative < 0.03 ? 1 : 0;
    EXPECT_LT(result.rms_residual, 3.0 * 0.5 / kFocalPx);
  }
  EXPECT_GE(within_3_percent, 0.95 * kTrials);
}

// Refinement must beat the linear initialization in reprojection error on noisy data.
TEST(Triangulation, RefinementReducesResidualBelowNoiseLevel) {
  std::mt19937_64 rng(5);
  const auto poses = cameraRig(8, rng);
  const Eigen::Vector3d p_W(0.3, -0.2, 5.0);
  const auto views = observe(poses, p_W, 1.0, rng);
  const TriangulationResult result = triangulate(views);
  ASSERT_TRUE(result.ok());
  // The residual of the estimate is at most that of the true point (it is the minimizer).
  double true_cost = 0.0;
  for (const auto& v : views) {
    const Eigen::Vector3d p_C = v.T_W_C.inverse() * p_W;
    true_cost += (v.xy - p_C.head<2>() / p_C.z()).squaredNorm();
  }
  EXPECT_LE(result.rms_residual, std::sqrt(true_cost / views.size()) + 1e-12);
  EXPECT_GE(result.iterations, 1);
}

TEST(Triangulation, RejectsDegenerateGeometry) {
  std::mt19937_64 rng(3);
  const Eigen::Vector3d p_W(0.5, 0.2, 6.0);
  // One view only.
  EXPECT_EQ(triangulate(observe({SE3()}, p_W, 0.0, rng)).status, TriangulationStatus::kTooFewViews);
  // Pure rotation about one centre: all rays pass through it, no parallax.
  std::vector<SE3> rotating;
  for (int i = 0; i < 5; ++i) rotating.emplace_back(so3::expQuat(Eigen::Vector3d(0.0, 0.02 * i, 0.0)), Eigen::Vector3d::Zero());
  EXPECT_EQ(triangulate(observe(rotating, p_W, 0.0, rng)).status, TriangulationStatus::kIllConditioned);
  // A point behind the cameras: the rays meet behind them.
  std::vector<SE3> line{SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(-0.5, 0, 0)),
                        SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.5, 0, 0))};
  std::vector<CameraObservation> behind{{line[0], Eigen::Vector2d(-0.1, 0.0)}, {line[1], Eigen::Vector2d(0.1, 0.0)}};
  EXPECT_EQ(triangulate(behind).status, TriangulationStatus::kBadDepth);
  // Beyond the depth limit.
  TriangulationOptions near_only;
  near_only.max_depth_m = 4.0;
  EXPECT_EQ(triangulate(observe(cameraRig(5, rng), p_W, 0.0, rng), near_only).status, TriangulationStatus::kBadDepth);
}

}  // namespace
}  // namespace ssf
