#include <filesystem>

#include <opencv2/imgcodecs.hpp>

#include "ssf/datasets/sequence.h"
#include "ssf/estimator/input_error.h"

namespace ssf {

cv::Mat CameraStream::loadImage(std::size_t i, bool color) const {
  if (i >= frames.size()) {
    throw std::out_of_range("frame index " + std::to_string(i) + " >= " + std::to_string(frames.size()));
  }
  const std::string& path = frames[i].image_path;
  if (!std::filesystem::exists(path)) throw InputError(path, 0, "", "image listed but absent");
  cv::Mat image = cv::imread(path, color ? cv::IMREAD_COLOR : cv::IMREAD_GRAYSCALE);
  if (image.empty()) throw InputError(path, 0, "", "image could not be decoded");
  return image;
}

}  // namespace ssf
