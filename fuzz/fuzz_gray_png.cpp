// decodeGrayPng on arbitrary bytes: it may decline, but an image it returns must be the
// one OpenCV decodes from the same bytes (8-bit, one channel, same pixels).
#include <opencv2/imgcodecs.hpp>

#include "fuzz_support.h"
#include "ssf/datasets/gray_png.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::optional<cv::Mat> image = ssf::decodeGrayPng(data, size);
  if (!image) return 0;
  SSF_FUZZ_CHECK(image->type() == CV_8UC1 && image->rows > 0 && image->cols > 0);
  const std::vector<std::uint8_t> bytes(data, data + size);
  const cv::Mat reference = cv::imdecode(bytes, cv::IMREAD_GRAYSCALE);
  SSF_FUZZ_CHECK(!reference.empty() && reference.size() == image->size());
  SSF_FUZZ_CHECK(cv::countNonZero(reference != *image) == 0);
  return 0;
}
