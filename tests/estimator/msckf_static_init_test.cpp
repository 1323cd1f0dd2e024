// Static initialization of the MSCKF estimator with the visual stillness check: an IMU
// that looks still (constant-velocity motion, smooth flight) must not start the filter
// while the features move; a still camera and IMU do.
#include <cmath>

#include <gtest/gtest.h>

#include "ssf/estimator/msckf_estimator.h"

namespace ssf {
namespace {

constexpr double kFocalPx = 400.0;

FrameObservations grid(double shift_px, std::uint64_t first_id = 0, int count = 30) {
  FrameObservations obs;
  for (int k = 0; k < count; ++k) {
    const Eigen::Vector2d xy(-0.3 + 0.02 * k, 0.1 * std::sin(k));
    obs.push_back({first_id + static_cast<std::uint64_t>(k), xy + Eigen::Vector2d(shift_px / kFocalPx, 0.0)});
  }
  return obs;
}

TEST(FeatureDisparity, MeanDisplacementOfSharedIdsInPixels) {
  FrameObservations a = {{1, {0.0, 0.0}}, {2, {0.1, 0.0}}, {3, {0.2, 0.2}}};
  FrameObservations b = {{2, {0.1, 0.01}}, {3, {0.23, 0.24}}, {4, {0.0, 0.0}}};
  const FeatureDisparity d = featureDisparity(a, b, 100.0);
  EXPECT_EQ(d.common, 2);
  EXPECT_NEAR(d.mean_px, 0.5 * (1.0 + 5.0), 1e-9);  // 0.01 * 100 and |(0.03, 0.04)| * 100
}

TEST(FeatureDisparity, MotionReasons) {
  StaticInitOptions options;
  EXPECT_EQ(visualMotionReason(grid(0.0), grid(0.5), kFocalPx, options), "");
  EXPECT_NE(visualMotionReason(grid(0.0), grid(3.0), kFocalPx, options), "");
  // Most tracks lost: the camera moved even though the survivors did not.
  EXPECT_NE(visualMotionReason(grid(0.0), grid(0.0, 20), kFocalPx, options), "");
  // Too few features to tell: no objection from the image.
  EXPECT_EQ(visualMotionReason(grid(0.0, 0, 5), grid(0.0, 100, 5), kFocalPx, options), "");
}

// 3 s of a perfectly quiet IMU (level, still) at 200 Hz and 20 Hz frames whose features
// move `px_per_frame` to the right each frame (what a camera sees on a platform gliding
// at constant velocity); returns when the estimator initialized, if it did.
std::optional<TimestampNs> initializationTime(double px_per_frame, std::size_t* rejected) {
  MsckfEstimatorOptions options;
  options.filter.focal_length_px = kFocalPx;
  MsckfEstimator estimator(options, [&](const FrameInput& frame) { return grid(px_per_frame * static_cast<double>(frame.index)); });
  static const std::uint8_t pixel = 0;
  for (int i = 0; i <= 600; ++i) {
    ImuSample s;
    s.t_ns = 5'000'000LL * i;
    s.gyro = Eigen::Vector3d::Zero();
    s.accel = Eigen::Vector3d(0.0, 0.0, 9.81);
    estimator.feedImu(s);
    if (i % 10 == 0 && i > 0) {
      FrameInput frame;
      frame.t_ns = s.t_ns - 1;
      frame.index = static_cast<std::size_t>(i / 10);
      frame.image.width = frame.image.height = 1;
      frame.image.stride = 1;
      frame.image.data = &pixel;
      estimator.feedFrame(frame);
    }
  }
  *rejected = static_cast<std::size_t>(estimator.diagnostics().counters.at("static_init_rejected_visually"));
  return estimator.diagnostics().initialized_at_ns;
}

TEST(MsckfEstimatorStaticInit, MovingFeaturesBlockAStillLookingImu) {
  std::size_t rejected = 0;
  EXPECT_FALSE(initializationTime(2.0, &rejected).has_value());
  EXPECT_GT(rejected, 30u);
}

TEST(MsckfEstimatorStaticInit, StillCameraAndImuInitializeAfterTheWindow) {
  std::size_t rejected = 0;
  const auto t = initializationTime(0.0, &rejected);
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR(nsToSeconds(*t), 1.0, 0.06);  // the 1 s still window, then the next frame
  EXPECT_EQ(rejected, 0u);
}

}  // namespace
}  // namespace ssf
