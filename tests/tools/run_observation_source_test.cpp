// TrackerObservationSource (frontends/klt_observation_source.h), the glue `ssf run`
// feeds the MSCKF with: it must wrap pixels without copying, hand out exactly what the
// tracker computes (ids and undistorted normalized coordinates), and leave the
// tracker untouched on missing frames. The reference is a second KltTracker with the
// same options driven directly with cv::Mat frames.
#include <memory>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "ssf/frontends/klt_observation_source.h"
#include "ssf/frontends/klt_tracker.h"

namespace ssf {
namespace {

CameraModel testCamera() {
  CameraIntrinsics in;
  in.width = 320;
  in.height = 240;
  in.fx = 300.0;
  in.fy = 290.0;
  in.cx = 159.5;
  in.cy = 119.5;
  in.distortion = DistortionModel::kRadialTangential;
  in.coeffs = {-0.1, 0.02, 0.001, -0.0005};
  return CameraModel(in);
}

/// Seeded blurred noise shifted by (dx, dy) pixels: plenty of corners that LK can follow.
cv::Mat texturedFrame(double dx, double dy) {
  cv::Mat noise(240, 320, CV_8UC1);
  cv::RNG rng(7);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
  cv::Mat blurred;
  cv::GaussianBlur(noise, blurred, cv::Size(0, 0), 2.0);
  cv::normalize(blurred, blurred, 0, 255, cv::NORM_MINMAX);
  cv::Mat shifted;
  const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, dx, 0, 1, dy);
  cv::warpAffine(blurred, shifted, shift, blurred.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
  return shifted;
}

Image imageOf(const cv::Mat& mat) {
  auto pixels = std::make_shared<cv::Mat>(mat);  // shares the buffer
  Image image;
  image.width = mat.cols;
  image.height = mat.rows;
  image.channels = mat.channels();
  image.stride = mat.step[0];
  image.data = mat.data;
  image.owner = pixels;
  return image;
}

FrameInput frameOf(TimestampNs t_ns, const cv::Mat& mat) {
  FrameInput frame;
  frame.t_ns = t_ns;
  frame.image = mat.empty() ? Image{} : imageOf(mat);
  return frame;
}

void expectSameAsTracker(const FrameObservations& got, const TrackedFrame& want) {
  ASSERT_EQ(got.size(), want.features.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].id, want.features[i].id) << i;
    EXPECT_EQ(got[i].xy.x(), want.features[i].xn.x()) << i;  // same computation, bit-identical
    EXPECT_EQ(got[i].xy.y(), want.features[i].xn.y()) << i;
  }
}

TEST(WrapImage, SharesThePixelsWithoutCopying) {
  const cv::Mat mat = texturedFrame(0, 0);
  const cv::Mat wrapped = wrapImage(imageOf(mat));
  EXPECT_EQ(wrapped.data, mat.data);
  EXPECT_EQ(wrapped.type(), CV_8UC1);
  EXPECT_EQ(wrapped.step[0], mat.step[0]);
  EXPECT_EQ(cv::norm(wrapped, mat, cv::NORM_INF), 0.0);
}

TEST(WrapImage, HonoursARowStrideWiderThanTheImage) {
  const cv::Mat big = texturedFrame(0, 0);
  const cv::Mat roi = big(cv::Rect(10, 5, 100, 80));  // step = 320 bytes, width 100
  const cv::Mat wrapped = wrapImage(imageOf(roi));
  EXPECT_EQ(wrapped.at<std::uint8_t>(79, 99), big.at<std::uint8_t>(84, 109));
}

TEST(WrapImage, RejectsEmptyAndUnsupportedImages) {
  EXPECT_THROW(wrapImage(Image{}), std::invalid_argument);
  const cv::Mat two(10, 10, CV_8UC2, cv::Scalar(1, 2));
  EXPECT_THROW(wrapImage(imageOf(two)), std::invalid_argument);
}

TEST(TrackerObservationSource, GivesTheTrackersIdsAndNormalizedCoordinates) {
  KltOptions options;
  options.max_features = 120;
  KltTracker reference(options, testCamera());
  TrackerObservationSource source(std::make_unique<KltTracker>(options, testCamera()));
  std::size_t carried = 0;
  for (int k = 0; k < 4; ++k) {
    const cv::Mat frame = texturedFrame(1.5 * k, -0.7 * k);
    const TimestampNs t = 1'000'000'000 + k * 50'000'000;
    const FrameObservations got = source(frameOf(t, frame));
    const TrackedFrame want = reference.track(t, frame);
    expectSameAsTracker(got, want);
    if (k > 0) carried += static_cast<std::size_t>(want.stats.tracked);
  }
  EXPECT_GT(carried, 100u);  // ids persist across frames, so the MSCKF sees tracks
  EXPECT_EQ(source.stats().frames, 4u);
}

TEST(TrackerObservationSource, SkipsMissingFramesAndConvertsColour) {
  KltOptions options;
  KltTracker reference(options, testCamera());
  TrackerObservationSource source(std::make_unique<KltTracker>(options, testCamera()));
  const cv::Mat f0 = texturedFrame(0, 0), f2 = texturedFrame(2.0, 1.0);
  expectSameAsTracker(source(frameOf(0, f0)), reference.track(0, f0));
  // Missing frame: nothing observed, and the tracker continues from f0 as the reference does.
  EXPECT_TRUE(source(frameOf(50'000'000, cv::Mat())).empty());
  cv::Mat f2_bgr;
  cv::cvtColor(f2, f2_bgr, cv::COLOR_GRAY2BGR);  // BGR -> gray gives f2 back exactly
  expectSameAsTracker(source(frameOf(100'000'000, f2_bgr)), reference.track(100'000'000, f2));
  EXPECT_EQ(source.stats().frames, 2u);
}

TEST(TrackerObservationSource, RejectsANullTracker) {
  EXPECT_THROW(TrackerObservationSource(nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace ssf
