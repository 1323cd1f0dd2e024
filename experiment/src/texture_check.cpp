// Blank-frame check (see texture_check.h).
#include "ssf/experiment/texture_check.h"

#include <opencv2/core.hpp>

namespace ssf::experiment {

bool lacksTexture(const Image& image) {
  if (image.empty()) return false;  // a missing frame is counted as missing, not as blank
  // A header over the estimator's pixels: no copy, read only.
  const cv::Mat pixels(image.height, image.width * image.channels, CV_8UC1, const_cast<std::uint8_t*>(image.data),
                       image.stride);
  cv::Scalar mean, stddev;
  cv::meanStdDev(pixels, mean, stddev);
  return stddev[0] < kMinTextureStdDev;
}

}  // namespace ssf::experiment
