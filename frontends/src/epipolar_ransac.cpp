#include "ssf/frontends/epipolar_ransac.h"

#include <stdexcept>

#include <opencv2/calib3d.hpp>

namespace ssf {

std::vector<unsigned char> epipolarInliers(const std::vector<Eigen::Vector2d>& xn0,
                                           const std::vector<Eigen::Vector2d>& xn1,
                                           const EpipolarRansacOptions& options) {
  if (xn0.size() != xn1.size()) throw std::invalid_argument("epipolarInliers: point lists differ in length");
  std::vector<unsigned char> inliers(xn0.size(), 1);
  // OpenCV runs RANSAC from 15 matches on (LMedS below); with fewer, keep everything.
  constexpr std::size_t kMinMatches = 15;
  if (xn0.size() < kMinMatches) return inliers;

  std::vector<cv::Point2d> p0, p1;
  p0.reserve(xn0.size());
  p1.reserve(xn1.size());
  for (std::size_t i = 0; i < xn0.size(); ++i) {
    p0.emplace_back(xn0[i].x() * options.focal_px, xn0[i].y() * options.focal_px);
    p1.emplace_back(xn1[i].x() * options.focal_px, xn1[i].y() * options.focal_px);
  }
  cv::Mat mask;
  const cv::Mat F = cv::findFundamentalMat(p0, p1, cv::FM_RANSAC, options.threshold_px, options.confidence,
                                           options.max_iterations, mask);
  if (F.empty() || mask.total() != xn0.size()) return inliers;
  for (std::size_t i = 0; i < inliers.size(); ++i) inliers[i] = mask.at<unsigned char>(static_cast<int>(i)) != 0;
  return inliers;
}

}  // namespace ssf
