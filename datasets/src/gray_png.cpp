#include "ssf/datasets/gray_png.h"

#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include <libdeflate.h>

namespace ssf {
namespace {

constexpr std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
// Far above any camera, far below what could overflow the buffer sizes.
constexpr std::uint32_t kMaxSide = 1u << 15;

std::uint32_t bigEndian32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | std::uint32_t{p[3]};
}

struct DecompressorDeleter {
  void operator()(libdeflate_decompressor* d) const { libdeflate_free_decompressor(d); }
};

libdeflate_decompressor* decompressor() {
  thread_local std::unique_ptr<libdeflate_decompressor, DecompressorDeleter> d(libdeflate_alloc_decompressor());
  return d.get();
}

// The header and the concatenated IDAT payload of an intact PNG; false on anything
// this decoder does not take (then OpenCV decides).
struct GrayPngLayout {
  std::uint32_t width = 0, height = 0;
  std::vector<std::uint8_t> compressed;
};

// Chunk type bytes are ASCII letters; libpng refuses a file with any other.
bool isChunkType(const std::uint8_t* type) {
  for (int i = 0; i < 4; ++i) {
    const std::uint8_t c = type[i];
    if (!((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'))) return false;
  }
  return true;
}

bool isSupportedHeader(const std::uint8_t* d, GrayPngLayout& layout) {
  layout.width = bigEndian32(d);
  layout.height = bigEndian32(d + 4);
  const bool gray8 = d[8] == 8 && d[9] == 0;                    // bit depth 8, colour type 0
  const bool standard = d[10] == 0 && d[11] == 0 && d[12] == 0;  // deflate, adaptive filters, no interlace
  return gray8 && standard && layout.width > 0 && layout.height > 0 && layout.width <= kMaxSide &&
         layout.height <= kMaxSide;
}

bool readLayout(const std::uint8_t* bytes, std::size_t size, GrayPngLayout& layout) {
  if (size < sizeof(kSignature) || std::memcmp(bytes, kSignature, sizeof(kSignature)) != 0) return false;
  std::size_t at = sizeof(kSignature);
  bool header = false, data_ended = false;
  while (size - at >= 12) {
    const std::uint32_t length = bigEndian32(bytes + at);
    if (length > size - at - 12) return false;
    const std::uint8_t* type = bytes + at + 4;
    const std::uint8_t* data = type + 4;
    if (!isChunkType(type)) return false;
    if (libdeflate_crc32(0, type, length + 4u) != bigEndian32(data + length)) return false;
    at += 12u + length;
    if (std::memcmp(type, "IHDR", 4) == 0) {
      if (header || length != 13 || !isSupportedHeader(data, layout)) return false;
      header = true;
    } else if (!header) {
      return false;  // IHDR must come first
    } else if (std::memcmp(type, "IDAT", 4) == 0) {
      if (data_ended) return false;  // IDAT chunks must be consecutive
      layout.compressed.insert(layout.compressed.end(), data, data + length);
    } else if (std::memcmp(type, "IEND", 4) == 0) {
      return !layout.compressed.empty();
    } else {
      if (!layout.compressed.empty()) data_ended = true;
      if ((type[0] & 0x20) == 0) return false;  // an unknown critical chunk (PLTE included)
    }
  }
  return false;  // no IEND
}

std::uint8_t paeth(int a, int b, int c) {
  const int p = a + b - c;
  const int pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  if (pa <= pb && pa <= pc) return static_cast<std::uint8_t>(a);
  return static_cast<std::uint8_t>(pb <= pc ? b : c);
}

// Reverses one row's filter (one byte per pixel); `up` is the row above, zeros for the first.
bool unfilterRow(std::uint8_t filter, const std::uint8_t* in, const std::uint8_t* up, std::uint8_t* out, int width) {
  switch (filter) {
    case 0:
      std::memcpy(out, in, static_cast<std::size_t>(width));
      return true;
    case 1:
      out[0] = in[0];
      for (int i = 1; i < width; ++i) out[i] = static_cast<std::uint8_t>(in[i] + out[i - 1]);
      return true;
    case 2:
      for (int i = 0; i < width; ++i) out[i] = static_cast<std::uint8_t>(in[i] + up[i]);
      return true;
    case 3:
      out[0] = static_cast<std::uint8_t>(in[0] + (up[0] >> 1));
      for (int i = 1; i < width; ++i) out[i] = static_cast<std::uint8_t>(in[i] + ((out[i - 1] + up[i]) >> 1));
      return true;
    case 4:
      out[0] = static_cast<std::uint8_t>(in[0] + up[0]);
      for (int i = 1; i < width; ++i) out[i] = static_cast<std::uint8_t>(in[i] + paeth(out[i - 1], up[i], up[i - 1]));
      return true;
    default:
      return false;
  }
}

}  // namespace

std::optional<cv::Mat> decodeGrayPng(const std::uint8_t* bytes, std::size_t size) {
  GrayPngLayout layout;
  if (bytes == nullptr || !readLayout(bytes, size, layout)) return std::nullopt;
  const int width = static_cast<int>(layout.width), height = static_cast<int>(layout.height);
  const std::size_t stride = layout.width + 1u;  // the filter byte, then the pixels
  thread_local std::vector<std::uint8_t> filtered;
  filtered.resize(stride * layout.height);
  std::size_t produced = 0;
  if (libdeflate_zlib_decompress(decompressor(), layout.compressed.data(), layout.compressed.size(), filtered.data(),
                                 filtered.size(), &produced) != LIBDEFLATE_SUCCESS ||
      produced != filtered.size()) {
    return std::nullopt;
  }
  cv::Mat image(height, width, CV_8UC1);
  const std::vector<std::uint8_t> zeros(layout.width, 0);
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* row = filtered.data() + stride * static_cast<std::size_t>(y);
    const std::uint8_t* up = y == 0 ? zeros.data() : image.ptr<std::uint8_t>(y - 1);
    if (!unfilterRow(row[0], row + 1, up, image.ptr<std::uint8_t>(y), width)) return std::nullopt;
  }
  return image;
}

}  // namespace ssf
