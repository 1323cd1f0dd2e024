#include "ssf/degradations/image_degradations.h"

#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "ssf/degradations/degradation_plan.h"

namespace ssf {
namespace {

void requireEightBit(const cv::Mat& image) {
  if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3)) {
    throw std::invalid_argument("image degradations need 8-bit images with 1 or 3 channels");
  }
}

double parameter(const AppliedDegradation& entry, const char* key) {
  const auto it = entry.parameters.find(key);
  if (it == entry.parameters.end()) {
    throw std::invalid_argument("label of " + toString(entry.kind) + " lacks parameter '" + key + "'");
  }
  return it->second;
}

}  // namespace

void occludeImage(cv::Mat& image, const cv::Rect& patch, int fill) {
  requireEightBit(image);
  const cv::Rect clipped = patch & cv::Rect(0, 0, image.cols, image.rows);
  if (clipped.empty()) return;
  image(clipped).setTo(cv::Scalar::all(fill));
}

void blurImage(cv::Mat& image, double sigma_x, double sigma_y) {
  requireEightBit(image);
  if (!(sigma_x > 0.0) || !(sigma_y > 0.0)) throw std::invalid_argument("blurImage: sigma must be > 0");
  const int radius_x = static_cast<int>(std::ceil(4.0 * sigma_x));
  const int radius_y = static_cast<int>(std::ceil(4.0 * sigma_y));
  cv::Mat work;
  image.convertTo(work, CV_32F);
  cv::GaussianBlur(work, work, cv::Size(2 * radius_x + 1, 2 * radius_y + 1), sigma_x, sigma_y, cv::BORDER_REFLECT_101);
  work.convertTo(image, image.type());  // rounds to nearest, saturates
}

std::size_t addSaltAndPepper(cv::Mat& image, double fraction, CounterRng& rng) {
  requireEightBit(image);
  if (fraction <= 0.0) return 0;
  const double half = 0.5 * fraction;
  const int channels = image.channels();
  std::size_t changed = 0;
  for (int r = 0; r < image.rows; ++r) {
    std::uint8_t* row = image.ptr<std::uint8_t>(r);
    for (int c = 0; c < image.cols; ++c) {
      const double u = rng.uniform();
      if (u >= fraction) continue;
      const std::uint8_t value = u < half ? 0 : 255;
      for (int ch = 0; ch < channels; ++ch) row[c * channels + ch] = value;
      ++changed;
    }
  }
  return changed;
}

cv::Mat degradeImage(const cv::Mat& clean, const FrameLabel& label, std::uint64_t seed, std::size_t camera,
                     int label_width, int label_height) {
  cv::Mat image = clean.clone();
  const auto* occlusion = label.find(DegradationKind::kOcclusion);
  const auto* blur = label.find(DegradationKind::kBlurNoise);
  if (!occlusion && !blur) return image;
  requireEightBit(image);
  if (label_width <= 0 || label_height <= 0) throw std::invalid_argument("degradeImage: label size must be > 0");
  const double scale_x = static_cast<double>(image.cols) / label_width;
  const double scale_y = static_cast<double>(image.rows) / label_height;

  if (occlusion) {
    const cv::Rect patch(static_cast<int>(std::lround(parameter(*occlusion, "x") * scale_x)),
                         static_cast<int>(std::lround(parameter(*occlusion, "y") * scale_y)),
                         static_cast<int>(std::lround(parameter(*occlusion, "width") * scale_x)),
                         static_cast<int>(std::lround(parameter(*occlusion, "height") * scale_y)));
    occludeImage(image, patch, static_cast<int>(parameter(*occlusion, "fill")));
  }
  if (blur) {
    blurImage(image, parameter(*blur, "sigma_x") * scale_x, parameter(*blur, "sigma_y") * scale_y);
    CounterRng rng{seed, static_cast<std::uint64_t>(DegradationKind::kBlurNoise), label.frame_index, camera,
                   static_cast<std::uint64_t>(RandomPurpose::kPixelNoise)};
    addSaltAndPepper(image, parameter(*blur, "salt_pepper_fraction"), rng);
  }
  return image;
}

}  // namespace ssf
