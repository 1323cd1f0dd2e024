#pragma once
// cv::Mat (what the readers return) -> ssf::Image (what estimators take), without
// copying: the Image view shares the pixels and keeps them alive.
#include <opencv2/core/mat.hpp>

#include "ssf/core/image.h"

namespace ssf {

Image imageFromMat(cv::Mat mat);

}  // namespace ssf
