#pragma once
// Synthetic test images for the front-end tests: smooth random texture (corners
// everywhere, exact sub-pixel shifts by bilinear warping) and a pinhole camera.
#include <cstdint>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "ssf/estimator/camera.h"

namespace ssf::test {

/// Blurred uniform noise, stretched to [0, 255]; the same seed gives the same image.
inline cv::Mat texturedImage(int width, int height, std::uint64_t seed, double blur_sigma_px = 2.0) {
  cv::RNG rng(seed);
  cv::Mat noise(height, width, CV_32FC1);
  rng.fill(noise, cv::RNG::UNIFORM, 0.0, 1.0);
  cv::Mat smooth;
  cv::GaussianBlur(noise, smooth, cv::Size(0, 0), blur_sigma_px, blur_sigma_px, cv::BORDER_REFLECT_101);
  cv::Mat out;
  cv::normalize(smooth, smooth, 0.0, 255.0, cv::NORM_MINMAX);
  smooth.convertTo(out, CV_8UC1);
  return out;
}

/// `image` moved by (dx, dy): content at p appears at p + (dx, dy).
inline cv::Mat shifted(const cv::Mat& image, double dx, double dy) {
  const cv::Mat M = (cv::Mat_<double>(2, 3) << 1, 0, dx, 0, 1, dy);
  cv::Mat out;
  cv::warpAffine(image, out, M, image.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT_101);
  return out;
}

/// The view `view` of `world` before and after the world moves by (dx, dy). Taking both
/// from a larger texture keeps every pixel of the view a true shift (no border fill).
struct ShiftedViews {
  cv::Mat before, after;
};
inline ShiftedViews shiftedViews(const cv::Mat& world, const cv::Rect& view, double dx, double dy) {
  return {world(view).clone(), shifted(world, dx, dy)(view).clone()};
}

/// Distortion-free pinhole matching an image of the given size.
inline CameraModel pinholeCamera(int width, int height, double focal_px = 450.0) {
  CameraIntrinsics k;
  k.width = width;
  k.height = height;
  k.fx = k.fy = focal_px;
  k.cx = 0.5 * (width - 1);
  k.cy = 0.5 * (height - 1);
  return CameraModel(k);
}

}  // namespace ssf::test
