#include "ssf/datasets/image_view.h"

#include <memory>
#include <utility>

namespace ssf {

Image imageFromMat(cv::Mat mat) {
  auto pixels = std::make_shared<cv::Mat>(std::move(mat));
  Image image;
  image.width = pixels->cols;
  image.height = pixels->rows;
  image.channels = pixels->channels();
  image.stride = pixels->step[0];
  image.data = pixels->data;
  image.owner = pixels;
  return image;
}

}  // namespace ssf
