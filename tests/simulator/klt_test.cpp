// The rendered sequences are trackable by OpenCV KLT (goodFeaturesToTrack +
// calcOpticalFlowPyrLK with a 0.5 px forward-backward check), over 10 consecutive frames
// of every profile at 256x128 and 752x480:
//  - with re-detection after every frame (as a VIO front end runs), >= 150 features pass
//    each frame-to-frame step;
//  - without re-detection, >= 150 of the first frame's features survive all 10 frames,
//    except for the car at 256x128: at 10 Hz and ~12 m/s most of its view (road, near
//    facades) leaves the image or changes scale within 1 s, and about 70 survive.
#include <algorithm>
#include <string>
#include <vector>
#include <tuple>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "ssf/simulator/simulation.h"

namespace ssf::simulator {
namespace {

struct TrackCounts {
  int survivors = 0;          ///< first-frame features alive after all 10 frames
  int fewest_per_step = 0;    ///< fewest features passing one step, re-detecting each frame
};

/// Forward-backward checked LK from `previous` to `next`; returns the tracked points.
std::vector<cv::Point2f> trackStep(const cv::Mat& previous, const cv::Mat& next, const std::vector<cv::Point2f>& points) {
  if (points.empty()) return {};
  std::vector<cv::Point2f> forward, backward;
  std::vector<uchar> status_f, status_b;
  std::vector<float> error;
  const cv::Size window(21, 21);
  cv::calcOpticalFlowPyrLK(previous, next, points, forward, status_f, error, window, 3);
  cv::calcOpticalFlowPyrLK(next, previous, forward, backward, status_b, error, window, 3);
  std::vector<cv::Point2f> kept;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const bool inside = forward[i].x >= 0 && forward[i].y >= 0 && forward[i].x < next.cols && forward[i].y < next.rows;
    if (status_f[i] && status_b[i] && inside && cv::norm(backward[i] - points[i]) < 0.5) kept.push_back(forward[i]);
  }
  return kept;
}

TrackCounts trackThroughTenFrames(MotionProfile profile, int width, int height) {
  SimulationConfig config = defaultSimulationConfig(profile);
  config.seed = 21;
  config.duration_s = 4.0;
  config.camera.width = width;
  config.camera.height = height;
  const Simulation sim(config);
  const std::size_t first = sim.frameCount() / 4;
  const double min_distance = width >= 640 ? 8.0 : 3.0;
  auto detect = [&](const cv::Mat& image) {
    std::vector<cv::Point2f> points;
    cv::goodFeaturesToTrack(image, points, 1000, 0.01, min_distance);
    return points;
  };
  cv::Mat previous = sim.renderFrame(first);
  std::vector<cv::Point2f> survivors = detect(previous);
  TrackCounts counts;
  counts.fewest_per_step = 1 << 30;
  for (std::size_t f = first + 1; f <= first + 10; ++f) {
    const cv::Mat next = sim.renderFrame(f);
    survivors = trackStep(previous, next, survivors);
    counts.fewest_per_step =
        std::min(counts.fewest_per_step, static_cast<int>(trackStep(previous, next, detect(previous)).size()));
    previous = next;
  }
  counts.survivors = static_cast<int>(survivors.size());
  return counts;
}

class KltTracking : public ::testing::TestWithParam<std::tuple<MotionProfile, int, int>> {};

TEST_P(KltTracking, TracksAtLeast150FeaturesThroughTenFrames) {
  const auto [profile, width, height] = GetParam();
  const TrackCounts counts = trackThroughTenFrames(profile, width, height);
  RecordProperty("survivors", counts.survivors);
  RecordProperty("fewest_per_step", counts.fewest_per_step);
  EXPECT_GE(counts.fewest_per_step, 150) << toString(profile) << " at " << width << "x" << height;
  const bool fast_low_res = profile == MotionProfile::kCar && width < 640;
  EXPECT_GE(counts.survivors, fast_low_res ? 60 : 150) << toString(profile) << " at " << width << "x" << height;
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
