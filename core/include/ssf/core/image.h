#pragma once
// A read-only 8-bit image handed to estimators. Keeps estimator/ free of OpenCV:
// front ends wrap it in a cv::Mat header without copying; `owner` keeps the
// pixels alive for as long as the view is held.
#include <cstddef>
#include <cstdint>
#include <memory>

namespace ssf {

struct Image {
  int width = 0;                       ///< [px]
  int height = 0;                      ///< [px]
  int channels = 1;                    ///< 1 = gray, 3 = BGR
  std::size_t stride = 0;              ///< bytes per row
  const std::uint8_t* data = nullptr;  ///< first pixel; null = no image
  std::shared_ptr<const void> owner;   ///< keeps `data` alive

  bool empty() const { return data == nullptr || width <= 0 || height <= 0; }
};

}  // namespace ssf
