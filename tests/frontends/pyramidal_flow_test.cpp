// Pyramidal LK and the forward-backward check on exactly shifted synthetic images.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "ssf/frontends/pyramidal_flow.h"
#include "synthetic_images.h"

namespace ssf {
namespace {

std::vector<cv::Point2f> gridPoints(int width, int height, int step, int margin) {
  std::vector<cv::Point2f> points;
  for (int y = margin; y < height - margin; y += step) {
    for (int x = margin; x < width - margin; x += step) points.emplace_back(static_cast<float>(x), static_cast<float>(y));
  }
  return points;
}

TEST(PyramidalFlow, RecoversKnownSubPixelShift) {
  const double dx = 2.35, dy = -1.6;
  const test::ShiftedViews views =
      test::shiftedViews(test::texturedImage(520, 440, 11), cv::Rect(100, 100, 320, 240), dx, dy);
  const cv::Mat& frame0 = views.before;
  const cv::Mat& frame1 = views.after;
  const KltOptions options;
  const FlowPyramid p0 = buildFlowPyramid(frame0, options);
  const FlowPyramid p1 = buildFlowPyramid(frame1, options);
  const std::vector<cv::Point2f> points = gridPoints(320, 240, 20, 30);
  const FlowResult flow = trackPyramidalLk(p0, p1, points, options);
  ASSERT_EQ(flow.points.size(), points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    ASSERT_TRUE(flow.ok[i]) << i;
    EXPECT_NEAR(flow.points[i].x - points[i].x, dx, 0.1) << i;  // grid points, not corners
    EXPECT_NEAR(flow.points[i].y - points[i].y, dy, 0.1) << i;
  }
}

TEST(PyramidalFlow, ForwardBackwardErrorFlagsCorruptedMatches) {
  const test::ShiftedViews views =
      test::shiftedViews(test::texturedImage(520, 440, 12), cv::Rect(100, 100, 320, 240), 1.5, 0.75);
  const cv::Mat& frame0 = views.before;
  const cv::Mat& frame1 = views.after;
  const KltOptions options;
  const FlowPyramid p0 = buildFlowPyramid(frame0, options);
  const FlowPyramid p1 = buildFlowPyramid(frame1, options);
  const std::vector<cv::Point2f> points = gridPoints(320, 240, 25, 40);
  std::vector<cv::Point2f> matches = trackPyramidalLk(p0, p1, points, options).points;
  // Every fifth match is moved by 3 px: the backward flow from there lands 3 px off.
  std::vector<bool> corrupted(points.size(), false);
  for (std::size_t i = 0; i < points.size(); i += 5) {
    matches[i] += cv::Point2f(2.4f, -1.8f);
    corrupted[i] = true;
  }
  const std::vector<float> errors = forwardBackwardErrors(p0, p1, points, matches, options);
  ASSERT_EQ(errors.size(), points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (corrupted[i]) {
      EXPECT_NEAR(errors[i], 3.0, 0.1) << i;
    } else {
      EXPECT_LT(errors[i], 0.05) << i;
    }
  }
}

TEST(PyramidalFlow, PyramidDoesNotAliasTheInputImage) {
  cv::Mat frame = test::texturedImage(160, 120, 13);
  const KltOptions options;
  const FlowPyramid pyramid = buildFlowPyramid(frame, options);
  const cv::Mat level0 = pyramid.front().clone();
  frame.setTo(cv::Scalar(0));
  EXPECT_EQ(cv::norm(pyramid.front(), level0, cv::NORM_INF), 0.0);
}

}  // namespace
}  // namespace ssf
