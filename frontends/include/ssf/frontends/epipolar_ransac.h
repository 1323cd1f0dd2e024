#pragma once
// Epipolar outlier rejection: a fundamental matrix fitted by RANSAC to undistorted
// normalized coordinates scaled by the focal length, so the threshold is in pixels
// of an ideal pinhole camera and the result does not depend on the lens distortion.
#include <vector>

#include <Eigen/Core>

namespace ssf {

struct EpipolarRansacOptions {
  double focal_px = 1.0;        ///< scale of the normalized coordinates (mean focal length) [px], > 0
  double threshold_px = 1.0;    ///< max distance of a point to its epipolar line [px], > 0
  double confidence = 0.999;    ///< RANSAC success probability [-], (0, 1)
  int max_iterations = 500;     ///< iteration cap [-], >= 1
};

/// Inlier flags (1 inlier, 0 outlier) of the matches xn0[i] <-> xn1[i]. With fewer than
/// 8 matches, or when no model can be fitted, every match is kept (flag 1).
/// Deterministic (OpenCV's RANSAC draws from a fixed seed).
std::vector<unsigned char> epipolarInliers(const std::vector<Eigen::Vector2d>& xn0,
                                           const std::vector<Eigen::Vector2d>& xn1,
                                           const EpipolarRansacOptions& options);

}  // namespace ssf
