// The rendered sequences are trackable: OpenCV KLT (goodFeaturesToTrack +
// calcOpticalFlowPyrLK with a forward-backward check) keeps >= 150 features through
// 10 consecutive frames of every profile, at 256x128 and at 752x480.
#include <string>
#include <tuple>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "ssf/simulator/simulation.h"

namespace ssf::simulator {
namespace {

int trackThroughTenFrames(MotionProfile profile, int width, int height) {
  SimulationConfig config = defaultSimulationConfig(profile);
  config.seed = 21;
  config.duration_s = 4.0;
  config.camera.width = width;
  config.camera.height = height;
  const Simulation sim(config);
  const std::size_t first = sim.frameCount() / 4;
  cv::Mat previous = sim.renderFrame(first);
  std::vector<cv::Point2f> points;
  const double min_distance = width >= 640 ? 8.0 : 3.0;
  cv::goodFeaturesToTrack(previous, points, 1000, 0.01, min_distance);
  for (std::size_t f = first + 1; f <= first + 10; ++f) {
    const cv::Mat next = sim.renderFrame(f);
    std::vector<cv::Point2f> forward, backward;
    std::vector<uchar> status_f, status_b;
    std::vector<float> error;
    const cv::Size window(21, 21);
    cv::calcOpticalFlowPyrLK(previous, next, points, forward, status_f, error, window, 3);
    cv::calcOpticalFlowPyrLK(next, previous, forward, backward, status_b, error, window, 3);
    std::vector<cv::Point2f> kept;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const bool inside = forward[i].x >= 0 && forward[i].y >= 0 && forward[i].x < width && forward[i].y < height;
      if (status_f[i] && status_b[i] && inside && cv::norm(backward[i] - points[i]) < 0.5) kept.push_back(forward[i]);
    }
    points = kept;
    previous = next;
  }
  return static_cast<int>(points.size());
}

class KltTracking : public ::testing::TestWithParam<std::tuple<MotionProfile, int, int>> {};

TEST_P(KltTracking, KeepsAtLeast150FeaturesThroughTenFrames) {
  const auto [profile, width, height] = GetParam();
  const int tracked = trackThroughTenFrames(profile, width, height);
  RecordProperty("tracked", tracked);
  EXPECT_GE(tracked, 150) << toString(profile) << " at " << width << "x" << height;
}

INSTANTIATE_TEST_SUITE_P(
    Profiles, KltTracking,
    ::testing::Values(std::make_tuple(MotionProfile::kCar, 256, 128), std::make_tuple(MotionProfile::kMav, 256, 128),
                      std::make_tuple(MotionProfile::kHandheld, 256, 128),
                      std::make_tuple(MotionProfile::kCar, 752, 480), std::make_tuple(MotionProfile::kMav, 752, 480),
                      std::make_tuple(MotionProfile::kHandheld, 752, 480)),
    [](const auto& param_info) {
      return toString(std::get<0>(param_info.param)) + "_" + std::to_string(std::get<1>(param_info.param)) + "x" +
             std::to_string(std::get<2>(param_info.param));
    });

}  // namespace
}  // namespace ssf::simulator
