// Epipolar RANSAC: matches from a known two-view geometry, some moved off their
// epipolar lines; only those must be rejected.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "ssf/frontends/epipolar_ransac.h"

namespace ssf {
namespace {

struct TwoViews {
  std::vector<Eigen::Vector2d> xn0, xn1;
  Eigen::Matrix3d E;  ///< x1^T E x0 = 0
};

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// Landmarks 2..8 m in front of camera 0; camera 1 is rotated and translated.
TwoViews makeTwoViews(int count, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> lateral(-0.6, 0.6), depth(2.0, 8.0);
  const Eigen::Matrix3d R_10 = Eigen::AngleAxisd(0.05, Eigen::Vector3d(0.2, 1.0, 0.1).normalized()).toRotationMatrix();
  const Eigen::Vector3d t_10(0.25, -0.04, 0.06);
  TwoViews views;
  views.E = skew(t_10) * R_10;
  while (static_cast<int>(views.xn0.size()) < count) {
    const double z = depth(rng);
    const Eigen::Vector3d p0(lateral(rng) * z, lateral(rng) * z * 0.7, z);
    const Eigen::Vector3d p1 = R_10 * p0 + t_10;
    if (p1.z() < 0.5) continue;
    views.xn0.push_back(p0.head<2>() / p0.z());
    views.xn1.push_back(p1.head<2>() / p1.z());
  }
  return views;
}

// Distance [px at focal f] of x1 to the epipolar line of x0.
double epipolarDistancePx(const Eigen::Matrix3d& E, const Eigen::Vector2d& x0, const Eigen::Vector2d& x1, double f) {
  const Eigen::Vector3d line = E * x0.homogeneous();
  return std::abs(line.dot(x1.homogeneous())) / line.head<2>().norm() * f;
}

TEST(EpipolarRansac, RejectsExactlyThePointsMovedOffTheEpipolarGeometry) {
  constexpr double kFocal = 450.0;
  TwoViews views = makeTwoViews(150, 3);
  std::vector<bool> moved(views.xn0.size(), false);
  for (std::size_t i = 0; i < views.xn0.size(); i += 6) {
    // Perpendicular to the epipolar line by 4 px (alternating sides).
    const Eigen::Vector3d line = views.E * views.xn0[i].homogeneous();
    const Eigen::Vector2d normal = line.head<2>().normalized();
    views.xn1[i] += ((i / 6) % 2 == 0 ? 4.0 : -4.0) / kFocal * normal;
    moved[i] = true;
  }
  for (std::size_t i = 0; i < views.xn0.size(); ++i) {
    ASSERT_NEAR(epipolarDistancePx(views.E, views.xn0[i], views.xn1[i], kFocal), moved[i] ? 4.0 : 0.0, 1e-9);
  }
  EpipolarRansacOptions options;
  options.focal_px = kFocal;
  options.threshold_px = 1.0;
  const std::vector<unsigned char> inlier = epipolarInliers(views.xn0, views.xn1, options);
  ASSERT_EQ(inlier.size(), views.xn0.size());
  for (std::size_t i = 0; i < inlier.size(); ++i) EXPECT_EQ(inlier[i] != 0, !moved[i]) << "match " << i;
}

TEST(EpipolarRansac, KeepsNoisyInliersWithinThreshold) {
  constexpr double kFocal = 450.0;
  TwoViews views = makeTwoViews(120, 4);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.1 / kFocal);  // 0.1 px
  for (auto& x : views.xn1) x += Eigen::Vector2d(noise(rng), noise(rng));
  EpipolarRansacOptions options;
  options.focal_px = kFocal;
  options.threshold_px = 1.0;
  const std::vector<unsigned char> inlier = epipolarInliers(views.xn0, views.xn1, options);
  int kept = 0;
  for (const unsigned char v : inlier) kept += v;
  EXPECT_EQ(kept, static_cast<int>(views.xn0.size()));
}

TEST(EpipolarRansac, KeepsEverythingBelowFifteenMatches) {
  TwoViews views = makeTwoViews(14, 6);
  views.xn1[0] += Eigen::Vector2d(0.1, 0.1);  // an obvious outlier, kept: too few matches to judge
  const std::vector<unsigned char> inlier = epipolarInliers(views.xn0, views.xn1, EpipolarRansacOptions{});
  EXPECT_EQ(inlier, std::vector<unsigned char>(14, 1));
}

TEST(EpipolarRansac, RejectsListsOfDifferentLength) {
  EXPECT_THROW(epipolarInliers(std::vector<Eigen::Vector2d>(20), std::vector<Eigen::Vector2d>(19), {}),
               std::invalid_argument);
}

}  // namespace
}  // namespace ssf
