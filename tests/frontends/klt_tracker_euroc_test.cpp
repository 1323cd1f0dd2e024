// KltTracker on the real EuRoC V1_01_easy excerpt (the platform stands still there, so
// tracks must persist with near-zero flow). Skipped when ../shared/data is absent.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <vector>

#include <opencv2/calib3d.hpp>

#include "ssf/datasets/euroc.h"
#include "ssf/frontends/klt_tracker.h"
#include "test_data.h"

namespace ssf {
namespace {

constexpr const char* kExcerpt = "euroc/V1_01_easy_excerpt";
constexpr std::size_t kFrames = 10;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

class KltTrackerEuroc : public ::testing::Test {
 protected:
  void SetUp() override {
    SSF_REQUIRE_SHARED_DATA(kExcerpt);
    const Sequence sequence = readEurocAsl(test::sharedDataDir() / kExcerpt);
    ASSERT_FALSE(sequence.cameras.empty());
    camera_ = sequence.cameras[0];
    ASSERT_GE(camera_.frames.size(), kFrames);
    for (std::size_t i = 0; i < kFrames; ++i) images_.push_back(camera_.loadImage(i));
  }

  std::vector<TrackedFrame> run(const KltOptions& options) const {
    KltTracker tracker(options, CameraModel(camera_.calibration.intrinsics));
    std::vector<TrackedFrame> out;
    for (std::size_t i = 0; i < kFrames; ++i) out.push_back(tracker.track(camera_.frames[i].t_ns, images_[i]));
    return out;
  }

  CameraStream camera_;
  std::vector<cv::Mat> images_;
};

TEST_F(KltTrackerEuroc, TracksPersistWithNearZeroFlowOnAStillPlatform) {
  const KltOptions options;
  const std::vector<TrackedFrame> frames = run(options);
  std::map<TrackId, Eigen::Vector2d> first;
  for (const TrackedFeature& f : frames[0].features) first.emplace(f.id, f.uv);

  for (std::size_t k = 0; k < frames.size(); ++k) {
    EXPECT_GE(frames[k].features.size(), 150u) << "frame " << k;
    EXPECT_LE(frames[k].features.size(), static_cast<std::size_t>(options.max_features)) << "frame " << k;
  }
  for (std::size_t k = 1; k < frames.size(); ++k) {
    std::map<TrackId, Eigen::Vector2d> before;
    for (const TrackedFeature& f : frames[k - 1].features) before.emplace(f.id, f.uv);
    std::vector<double> flow;
    for (const TrackedFeature& f : frames[k].features) {
      const auto it = before.find(f.id);
      if (it != before.end()) flow.push_back((f.uv - it->second).norm());
    }
    EXPECT_GE(flow.size(), 150u) << "frame " << k;
    EXPECT_LT(median(flow), 1.0) << "frame " << k;
  }
  // Tracks of the first frame still alive in the last, with the same id and place.
  std::vector<double> drift;
  for (const TrackedFeature& f : frames.back().features) {
    const auto it = first.find(f.id);
    if (it == first.end()) continue;
    EXPECT_EQ(f.length, static_cast<int>(kFrames)) << "id " << f.id;
    EXPECT_EQ(f.first_t_ns, frames[0].t_ns);
    drift.push_back((f.uv - it->second).norm());
  }
  EXPECT_GE(drift.size(), 150u) << "tracks of frame 0 that reach frame " << kFrames - 1;
  EXPECT_LT(median(drift), 1.0);
}

TEST_F(KltTrackerEuroc, NormalizedCoordinatesMatchOpenCvUndistortion) {
  const std::vector<TrackedFrame> frames = run(KltOptions{});
  const CameraIntrinsics& k = camera_.calibration.intrinsics;
  const cv::Matx33d K(k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
  std::vector<cv::Point2d> uv, xn;
  for (const TrackedFeature& f : frames.back().features) uv.emplace_back(f.uv.x(), f.uv.y());
  cv::undistortPoints(uv, xn, K, k.coeffs, cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 200, 1e-14));
  ASSERT_EQ(xn.size(), frames.back().features.size());
  for (std::size_t i = 0; i < xn.size(); ++i) {
    EXPECT_NEAR(frames.back().features[i].xn.x(), xn[i].x, 1e-6) << i;
    EXPECT_NEAR(frames.back().features[i].xn.y(), xn[i].y, 1e-6) << i;
  }
}

TEST_F(KltTrackerEuroc, TwoRunsAreIdentical) {
  KltOptions options;
  options.equalization = ImageEqualization::kHistogram;
  const auto a = run(options), b = run(options);
  for (std::size_t k = 0; k < kFrames; ++k) {
    ASSERT_EQ(a[k].features.size(), b[k].features.size()) << "frame " << k;
    for (std::size_t i = 0; i < a[k].features.size(); ++i) {
      EXPECT_EQ(a[k].features[i].id, b[k].features[i].id);
      EXPECT_EQ(a[k].features[i].uv, b[k].features[i].uv);
    }
  }
}

TEST_F(KltTrackerEuroc, FastDetectorAndSmallBudget) {
  KltOptions options;
  options.detector = CornerDetector::kFast;
  options.max_features = 150;
  const auto frames = run(options);
  for (std::size_t k = 0; k < kFrames; ++k) {
    EXPECT_LE(frames[k].features.size(), 150u) << "frame " << k;
    EXPECT_GE(frames[k].features.size(), 140u) << "frame " << k;
  }
}

}  // namespace
}  // namespace ssf
