// drawTracks: colours by track length, flow lines to the previous frame.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "ssf/frontends/track_drawing.h"

namespace ssf {
namespace {

TrackedFeature feature(TrackId id, double u, double v, int length) {
  TrackedFeature f;
  f.id = id;
  f.uv = Eigen::Vector2d(u, v);
  f.length = length;
  return f;
}

TEST(TrackDrawing, DrawsNewTracksRedMatureGreenAndFlowLines) {
  const cv::Mat gray(100, 200, CV_8UC1, cv::Scalar(0));
  TrackedFrame previous, current;
  previous.features = {feature(7, 150, 50, 9)};
  current.features = {feature(3, 40, 50, 1), feature(7, 170, 50, 10)};
  TrackDrawingOptions options;
  options.radius_px = 4;
  const cv::Mat canvas = drawTracks(gray, current, &previous, options);
  ASSERT_EQ(canvas.type(), CV_8UC3);
  ASSERT_EQ(canvas.size(), gray.size());
  EXPECT_EQ(canvas.at<cv::Vec3b>(50, 44), cv::Vec3b(0, 0, 255));    // new: red circle
  EXPECT_EQ(canvas.at<cv::Vec3b>(50, 174), cv::Vec3b(0, 255, 0));   // mature: green circle
  EXPECT_EQ(canvas.at<cv::Vec3b>(50, 160), cv::Vec3b(0, 255, 0));   // flow line 150 -> 170
  EXPECT_EQ(canvas.at<cv::Vec3b>(50, 100), cv::Vec3b(0, 0, 0));     // nothing in between
  EXPECT_EQ(canvas.at<cv::Vec3b>(50, 40), cv::Vec3b(0, 0, 0));      // circles are not filled
  EXPECT_EQ(cv::countNonZero(gray), 0);                              // input untouched
}

TEST(TrackDrawing, RejectsUnsupportedImagesAndOptions) {
  TrackedFrame frame;
  EXPECT_THROW(drawTracks(cv::Mat(10, 10, CV_32FC1), frame), std::invalid_argument);
  TrackDrawingOptions options;
  options.mature_length = 1;
  EXPECT_THROW(drawTracks(cv::Mat(10, 10, CV_8UC1), frame, nullptr, options), std::invalid_argument);
}

}  // namespace
}  // namespace ssf
