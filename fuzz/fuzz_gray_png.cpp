// decodeGrayPng on arbitrary bytes: it may decline, but an image it returns must be the
// one OpenCV decodes from the same bytes (8-bit, one channel, same pixels). A first byte
// 'c' has every chunk's CRC recomputed first, so that mutations get past the CRC checks
// into the header, the inflate and the unfiltering.
#include <libdeflate.h>

#include <opencv2/imgcodecs.hpp>

#include "fuzz_support.h"
#include "ssf/datasets/gray_png.h"

namespace {

std::uint32_t bigEndian32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | std::uint32_t{p[3]};
}

void fixChunkCrcs(std::vector<std::uint8_t>& png) {
  std::size_t at = 8;
  while (png.size() >= at + 12) {
    const std::uint32_t length = bigEndian32(png.data() + at);
    if (length > png.size() - at - 12) return;
    const std::uint32_t crc = libdeflate_crc32(0, png.data() + at + 4, length + 4u);
    for (int i = 0; i < 4; ++i) png[at + 8 + length + i] = static_cast<std::uint8_t>(crc >> (24 - 8 * i));
    at += 12u + length;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  std::vector<std::uint8_t> bytes(data + 1, data + size);
  if (data[0] == 'c') fixChunkCrcs(bytes);
  const std::optional<cv::Mat> image = ssf::decodeGrayPng(bytes.data(), bytes.size());
  if (!image) return 0;
  SSF_FUZZ_CHECK(image->type() == CV_8UC1 && image->rows > 0 && image->cols > 0);
  const cv::Mat reference = cv::imdecode(bytes, cv::IMREAD_GRAYSCALE);
  SSF_FUZZ_CHECK(!reference.empty() && reference.size() == image->size());
  SSF_FUZZ_CHECK(cv::countNonZero(reference != *image) == 0);
  return 0;
}
