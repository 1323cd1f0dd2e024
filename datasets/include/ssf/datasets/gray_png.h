#pragma once
// A fast decoder for the one PNG kind a camera folder almost always holds: 8-bit
// grayscale, not interlaced (EuRoC's cam0, every `ssf simulate` render). Inflating with
// libdeflate instead of zlib and unfiltering in one pass halves the decode, which was a
// quarter of `ssf run -e msckf`'s CPU at 752x480. Anything else (colour, 16 bits,
// palettes, interlacing, a damaged file) is declined, and the caller falls back to
// OpenCV, so every file decodes exactly as cv::imread(..., IMREAD_GRAYSCALE) would.
#include <cstddef>
#include <cstdint>
#include <optional>

#include <opencv2/core/mat.hpp>

namespace ssf {

/// The image in `bytes` (a whole PNG file) as CV_8UC1 when it is an intact 8-bit
/// grayscale, non-interlaced PNG (chunk CRCs and the zlib checksum verified); nullopt
/// otherwise, never a partial image.
std::optional<cv::Mat> decodeGrayPng(const std::uint8_t* bytes, std::size_t size);

}  // namespace ssf
