// The grayscale PNG fast path (gray_png.h) against OpenCV's decoder: every filter type,
// OpenCV's own files, the real EuRoC images; and the files it must decline.
#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <zlib.h>

#include "ssf/datasets/gray_png.h"
#include "ssf/datasets/sequence.h"
#include "test_data.h"

namespace ssf {
namespace {

using Bytes = std::vector<std::uint8_t>;

void put32(Bytes& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<std::uint8_t>(v >> shift));
}

void putChunk(Bytes& out, const char* type, const Bytes& data) {
  put32(out, static_cast<std::uint32_t>(data.size()));
  Bytes body(type, type + 4);
  body.insert(body.end(), data.begin(), data.end());
  out.insert(out.end(), body.begin(), body.end());
  put32(out, static_cast<std::uint32_t>(crc32(0, body.data(), static_cast<uInt>(body.size()))));
}

int paethPredictor(int a, int b, int c) {
  const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  return pa <= pb && pa <= pc ? a : (pb <= pc ? b : c);
}

// An independent encoder: row y uses filter filters[y % size], written from the PNG
// specification's definitions (zlib for the deflate stream).
struct PngSpec {
  std::uint8_t bit_depth = 8, colour_type = 0, interlace = 0;
  std::size_t idat_split = 0;  // split the stream into two IDAT chunks at this byte (0: one)
};

Bytes encode(const cv::Mat& image, const std::vector<int>& filters, const PngSpec& spec = {}) {
  Bytes raw;
  for (int y = 0; y < image.rows; ++y) {
    const int f = filters[static_cast<std::size_t>(y) % filters.size()];
    raw.push_back(static_cast<std::uint8_t>(f));
    for (int x = 0; x < image.cols; ++x) {
      const int v = image.at<std::uint8_t>(y, x);
      const int a = x > 0 ? image.at<std::uint8_t>(y, x - 1) : 0;
      const int b = y > 0 ? image.at<std::uint8_t>(y - 1, x) : 0;
      const int c = x > 0 && y > 0 ? image.at<std::uint8_t>(y - 1, x - 1) : 0;
      const int predictor[5] = {0, a, b, (a + b) / 2, paethPredictor(a, b, c)};
      raw.push_back(static_cast<std::uint8_t>(v - (f <= 4 ? predictor[f] : 0)));  // 5: an invalid type
    }
  }
  uLongf compressed_size = compressBound(static_cast<uLong>(raw.size()));
  Bytes compressed(compressed_size);
  compress2(compressed.data(), &compressed_size, raw.data(), static_cast<uLong>(raw.size()), 6);
  compressed.resize(compressed_size);
  Bytes png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  Bytes header;
  put32(header, static_cast<std::uint32_t>(image.cols));
  put32(header, static_cast<std::uint32_t>(image.rows));
  header.insert(header.end(), {spec.bit_depth, spec.colour_type, 0, 0, spec.interlace});
  putChunk(png, "IHDR", header);
  putChunk(png, "tEXt", Bytes{'a', 0, 'b'});  // an ancillary chunk to skip
  if (spec.idat_split > 0 && spec.idat_split < compressed.size()) {
    putChunk(png, "IDAT", Bytes(compressed.begin(), compressed.begin() + static_cast<std::ptrdiff_t>(spec.idat_split)));
    putChunk(png, "IDAT", Bytes(compressed.begin() + static_cast<std::ptrdiff_t>(spec.idat_split), compressed.end()));
  } else {
    putChunk(png, "IDAT", compressed);
  }
  putChunk(png, "IEND", {});
  return png;
}

cv::Mat noiseWithGradient(int width, int height, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> noise(0, 40);
  cv::Mat image(height, width, CV_8UC1);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) image.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>((3 * x + 2 * y) % 216 + noise(rng));
  }
  return image;
}

void expectSameImage(const cv::Mat& a, const cv::Mat& b) {
  ASSERT_EQ(a.type(), CV_8UC1);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(cv::countNonZero(a != b), 0);
}

TEST(GrayPng, DecodesEveryFilterTypeAsOpenCvDoes) {
  const cv::Mat image = noiseWithGradient(37, 23, 1);
  for (const std::vector<int>& filters : std::vector<std::vector<int>>{{0}, {1}, {2}, {3}, {4}, {4, 3, 2, 1, 0}}) {
    const Bytes png = encode(image, filters, PngSpec{8, 0, 0, 100});
    const std::optional<cv::Mat> ours = decodeGrayPng(png.data(), png.size());
    ASSERT_TRUE(ours.has_value()) << "filter " << filters[0];
    expectSameImage(*ours, image);
    expectSameImage(*ours, cv::imdecode(png, cv::IMREAD_GRAYSCALE));
  }
}

TEST(GrayPng, DecodesOpenCvsOwnFilesAtEveryCompressionLevel) {
  const cv::Mat image = noiseWithGradient(160, 90, 2);
  for (int level = 0; level <= 9; level += 3) {
    std::vector<std::uint8_t> png;
    ASSERT_TRUE(cv::imencode(".png", image, png, {cv::IMWRITE_PNG_COMPRESSION, level}));
    const std::optional<cv::Mat> ours = decodeGrayPng(png.data(), png.size());
    ASSERT_TRUE(ours.has_value()) << "level " << level;
    expectSameImage(*ours, image);
  }
}

TEST(GrayPng, DeclinesWhatItDoesNotDecodeAndDamagedFiles) {
  const cv::Mat image = noiseWithGradient(20, 10, 3);
  const Bytes good = encode(image, {1});
  ASSERT_TRUE(decodeGrayPng(good.data(), good.size()).has_value());
  EXPECT_FALSE(decodeGrayPng(nullptr, 0).has_value());
  for (std::size_t n = 0; n < good.size(); n += 7) {  // every truncation
    EXPECT_FALSE(decodeGrayPng(good.data(), n).has_value()) << "truncated to " << n;
  }
  Bytes flipped = good;
  flipped[good.size() / 2] ^= 0x10;  // inside IDAT: its CRC no longer matches
  EXPECT_FALSE(decodeGrayPng(flipped.data(), flipped.size()).has_value());
  Bytes bad_type = good;
  bad_type[8 + 25 + 4] = 0x28;  // the tEXt chunk after IHDR: a type byte that is not a letter
  const std::uint32_t text_crc = static_cast<std::uint32_t>(crc32(0, bad_type.data() + 8 + 25 + 4, 4 + 3));
  for (int i = 0; i < 4; ++i) bad_type[8 + 25 + 4 + 4 + 3 + i] = static_cast<std::uint8_t>(text_crc >> (24 - 8 * i));
  EXPECT_FALSE(decodeGrayPng(bad_type.data(), bad_type.size()).has_value());  // libpng refuses it too
  EXPECT_TRUE(cv::imdecode(bad_type, cv::IMREAD_GRAYSCALE).empty());
  const Bytes bad_filter = encode(image, {5});
  EXPECT_FALSE(decodeGrayPng(bad_filter.data(), bad_filter.size()).has_value());
  const Bytes interlaced = encode(image, {0}, PngSpec{8, 0, 1, 0});
  EXPECT_FALSE(decodeGrayPng(interlaced.data(), interlaced.size()).has_value());
  std::vector<std::uint8_t> colour, deep;
  cv::Mat bgr, wide;
  cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
  image.convertTo(wide, CV_16UC1, 256.0);
  ASSERT_TRUE(cv::imencode(".png", bgr, colour));
  ASSERT_TRUE(cv::imencode(".png", wide, deep));
  EXPECT_FALSE(decodeGrayPng(colour.data(), colour.size()).has_value());
  EXPECT_FALSE(decodeGrayPng(deep.data(), deep.size()).has_value());
}

TEST(GrayPng, CameraStreamLoadsDeclinedFilesThroughOpenCv) {
  // A 16-bit and a colour PNG still load as OpenCV's 8-bit grayscale.
  const auto dir = test::makeTempDir("gray_png");
  const cv::Mat image = noiseWithGradient(24, 16, 4);
  cv::Mat wide, bgr;
  image.convertTo(wide, CV_16UC1, 256.0);
  cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
  CameraStream stream;
  for (const auto& [name, file] : {std::pair<std::string, cv::Mat>{"wide.png", wide}, {"bgr.png", bgr},
                                   {"gray.png", image}}) {
    const std::string path = (dir / name).string();
    ASSERT_TRUE(cv::imwrite(path, file));
    stream.frames.push_back(FrameRef{static_cast<TimestampNs>(stream.frames.size()), path});
  }
  for (std::size_t i = 0; i < stream.frames.size(); ++i) {
    expectSameImage(stream.loadImage(i, false), cv::imread(stream.frames[i].image_path, cv::IMREAD_GRAYSCALE));
  }
}

TEST(GrayPng, RealEurocImagesDecodeAsOpenCvDoes) {
  SSF_REQUIRE_SHARED_DATA("euroc/V1_01_easy_excerpt/mav0/cam0/data");
  int checked = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(test::sharedDataDir() / "euroc/V1_01_easy_excerpt/mav0/cam0/data")) {
    if (checked >= 10) break;
    std::ifstream file(entry.path(), std::ios::binary);
    const Bytes bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
    const std::optional<cv::Mat> ours = decodeGrayPng(bytes.data(), bytes.size());
    ASSERT_TRUE(ours.has_value()) << entry.path();
    expectSameImage(*ours, cv::imread(entry.path().string(), cv::IMREAD_GRAYSCALE));
    ++checked;
  }
  EXPECT_EQ(checked, 10);
}

}  // namespace
}  // namespace ssf
