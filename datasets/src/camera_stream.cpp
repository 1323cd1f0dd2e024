#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "ssf/datasets/gray_png.h"
#include "ssf/datasets/sequence.h"
#include "ssf/core/input_error.h"

namespace ssf {
namespace {

// A grayscale load takes the fast path for 8-bit gray PNGs (gray_png.h) and OpenCV for
// everything else, with the same result.
cv::Mat readImage(const std::string& path, bool color) {
  if (!color) {
    thread_local std::vector<std::uint8_t> bytes;  // reused: a frame's file is the next one's size
    std::ifstream file(path, std::ios::binary | std::ios::ate);
    const std::streamoff size = file ? static_cast<std::streamoff>(file.tellg()) : -1;
    if (size > 0) {
      bytes.resize(static_cast<std::size_t>(size));
      file.seekg(0);
      if (file.read(reinterpret_cast<char*>(bytes.data()), size)) {
        if (std::optional<cv::Mat> image = decodeGrayPng(bytes.data(), bytes.size())) return *image;
      }
    }
  }
  return cv::imread(path, color ? cv::IMREAD_COLOR : cv::IMREAD_GRAYSCALE);
}

}  // namespace

cv::Mat CameraStream::loadImage(std::size_t i, bool color) const {
  if (i >= frames.size()) {
    throw std::out_of_range("frame index " + std::to_string(i) + " >= " + std::to_string(frames.size()));
  }
  const std::string& path = frames[i].image_path;
  if (!std::filesystem::exists(path)) throw InputError(path, 0, "", "image listed but absent");
  // The flags fix the channels (1 gray, 3 BGR) and the depth (8 bits) whatever the file holds.
  cv::Mat image = readImage(path, color);
  if (image.empty()) throw InputError(path, 0, "", "image could not be decoded (truncated or not an image?)");
  // Intrinsics are in pixels of the calibrated size: any other size would be used
  // with the wrong camera model without a word.
  const CameraIntrinsics& k = calibration.intrinsics;
  if (k.width > 0 && k.height > 0 && (image.cols != k.width || image.rows != k.height)) {
    throw InputError(path, 0, "", "image is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                                      " pixels but the calibration of " + calibration.name + " says " +
                                      std::to_string(k.width) + "x" + std::to_string(k.height) + " (resolution)");
  }
  return image;
}

}  // namespace ssf
