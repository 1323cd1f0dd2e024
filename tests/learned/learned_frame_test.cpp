// The network frame (camera vs body), the per-sequence step scale of the loss and the
// nested training subsets of the learning curves.
#include <cmath>
#include <numeric>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "learned_test_support.h"
#include "network_frame.h"
#include "preprocessing.h"
#include "ssf/datasets/dataset.h"
#include "ssf/core/so3.h"
#include "training_data.h"
#include "training_subset.h"

namespace ssf::learned {
namespace {

using test::randomPose;

std::array<double, 6> asDouble(const std::array<float, 6>& v) {
  std::array<double, 6> d{};
  for (int i = 0; i < 6; ++i) d[i] = v[i];
  return d;
}

// Independent reference: the camera poses in the world, T_W_C = T_W_B T_B_C.
TEST(NetworkFrame, CameraTargetIsTheMotionBetweenTheTwoCameraPoses) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const SE3 T_B_C = randomPose(rng, 2.0, 0.5), T_B_I = randomPose(rng, 1.0, 0.1);
    const SE3 T_W_B0 = randomPose(rng, 3.0, 5.0);
    const SE3 T_W_B1 = T_W_B0 * randomPose(rng, 0.2, 0.8);
    const SE3 T_C0_C1 = (T_W_B0 * T_B_C).inverse() * (T_W_B1 * T_B_C);
    const NetworkFrame camera("camera", T_B_C, T_B_I), body("body", T_B_C, T_B_I);
    const std::array<float, 6> target = camera.targetOf(T_W_B0.inverse() * T_W_B1);
    const Eigen::Vector3d r = so3::log(T_C0_C1.rotation());
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(target[c], T_C0_C1.translation()[c], 1e-5);
      EXPECT_NEAR(target[3 + c], r[c], 1e-6);
    }
    // And back: the network's answer in its frame becomes the body motion again.
    for (const NetworkFrame* frame : {&camera, &body}) {
      const SE3 T_body = T_W_B0.inverse() * T_W_B1;
      const SE3 back = frame->bodyMotionOf(asDouble(frame->targetOf(T_body)));
      EXPECT_NEAR((back.translation() - T_body.translation()).norm(), 0.0, 1e-5);
      EXPECT_NEAR(back.rotation().angularDistance(T_body.rotation()), 0.0, 1e-6);
    }
  }
}

// Kinematics: a constant rate w_I (sensor frame) for dt turns the rig by exp(R_B_I w_I dt),
// so the camera-frame gyro times dt must be the camera-frame target's rotation vector.
TEST(NetworkFrame, RotatedGyroIntegratesToTheCameraFrameRotation) {
  std::mt19937 rng(12);
  const SE3 T_B_C = randomPose(rng, 2.0, 0.3), T_B_I = randomPose(rng, 1.5, 0.1);
  const NetworkFrame camera("camera", T_B_C, T_B_I);
  const Eigen::Vector3d w_I(0.3, -0.7, 1.1), f_I(0.5, 9.6, -1.0);
  const double dt = 0.05;
  std::vector<float> window = {float(w_I.x()), float(w_I.y()), float(w_I.z()),
                               float(f_I.x()), float(f_I.y()), float(f_I.z()), float(dt)};
  camera.imuWindowToNetwork(window, kImuChannels);
  const SE3 turn(so3::expQuat(T_B_I.rotationMatrix() * w_I * dt), Eigen::Vector3d::Zero());
  const std::array<float, 6> target = camera.targetOf(turn);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(window[c] * dt, target[3 + c], 1e-6);
  // The specific force is a vector too: the same rotation, length kept; the window length is not a direction.
  const Eigen::Vector3d f_C = T_B_C.rotationMatrix().transpose() * T_B_I.rotationMatrix() * f_I;
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(window[3 + c], f_C[c], 1e-5);
  EXPECT_FLOAT_EQ(window[6], float(dt));
  // The body frame keeps the sensor's samples as they are (the models before the camera frame).
  std::vector<float> untouched = {1, 2, 3, 4, 5, 6, 7};
  NetworkFrame("body", T_B_C, T_B_I).imuWindowToNetwork(untouched, kImuChannels);
  EXPECT_EQ(untouched, (std::vector<float>{1, 2, 3, 4, 5, 6, 7}));
}

TEST(NetworkFrame, VariancesFollowTheAxesToTheBody) {
  // The car rig: camera z forward = body x, camera x = -body y, camera y = -body z.
  Eigen::Matrix3d R_B_C;
  R_B_C << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  const NetworkFrame camera("camera", SE3(R_B_C, Eigen::Vector3d(0.3, 0, 0.6)), SE3());
  const std::array<double, 6> body = camera.bodyVariancesOf({1, 2, 3, 4, 5, 6});
  const std::array<double, 6> expected = {3, 1, 2, 6, 4, 5};
  for (int i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(body[i], expected[i]) << i;
  // In the camera frame the mirror is diag(-1, 1, 1) through the camera centre.
  const std::array<float, 6> m = camera.mirror().mirrorTarget({0.1f, 0.2f, 0.9f, 0.01f, 0.02f, 0.03f});
  const std::array<float, 6> expected_m = {-0.1f, 0.2f, 0.9f, 0.01f, -0.02f, -0.03f};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(m[i], expected_m[i], 1e-6) << i;
}

// The step scale is the RMS target component of the sequence, recomputed here from the
// raw ground truth at the frame times.
TEST(TrainingData, StepScaleIsTheRmsCameraFrameStepOfTheSequence) {
  NetworkConfig network = test::tinyNetwork(FusionVariant::kSoft);
  network.frame = "camera";
  const TrainingSequence sequence(test::tinySequence(), network);
  const Sequence raw = readDataset(test::tinySequence());
  const CameraStream& cam = raw.cameras[0];
  const TimestampNs td = cam.calibration.time_offset_ns;
  const NetworkFrame frame("camera", cam.calibration.T_B_C, raw.imu_calibration.T_B_I);
  auto gtAt = [&](TimestampNs t) -> std::optional<SE3> {
    for (const auto& s : raw.ground_truth) if (s.t_ns == t) return s.T_W_B;
    return std::nullopt;
  };
  double sq_t = 0.0, sq_r = 0.0;
  int n = 0;
  for (std::size_t k = 1; k < cam.frames.size(); ++k) {
    const auto a = gtAt(cam.frames[k - 1].t_ns + td), b = gtAt(cam.frames[k].t_ns + td);
    ASSERT_TRUE(a && b) << "the simulator stamps ground truth at every frame time";
    const std::array<float, 6> target = frame.targetOf(a->inverse() * *b);
    for (int c = 0; c < 3; ++c) {
      sq_t += double(target[c]) * target[c];
      sq_r += double(target[3 + c]) * target[3 + c];
    }
    n += 3;
  }
  const std::array<float, 2> scale = sequence.stepScale();
  EXPECT_NEAR(scale[0], std::sqrt(sq_t / n), 1e-4 * scale[0]);
  EXPECT_NEAR(scale[1], std::sqrt(sq_r / n), 1e-4 * scale[1]);
  Batch batch;
  sequence.appendSubsequence(2, 3, nullptr, false, batch);
  ASSERT_EQ(batch.step_scale.size(), 6u);
  EXPECT_EQ(batch.step_scale[4], scale[0]);
  EXPECT_EQ(batch.step_scale[5], scale[1]);
}

TEST(TrainingSubset, SubsetsAreNestedEvenAndSorted) {
  std::vector<std::vector<std::size_t>> starts(4);
  for (std::size_t s = 0; s < starts.size(); ++s) {
    for (std::size_t k = 0; k < 250 * (s + 1); ++k) starts[s].push_back(8 * k);  // 250 .. 1000 subsequences
  }
  auto subset = [&](std::size_t pairs) {
    auto copy = starts;
    keepRandomSubset(copy, pairs, 8, 1);
    return copy;
  };
  const auto small = subset(800), large = subset(4000), all = subset(1'000'000);
  auto count = [](const std::vector<std::vector<std::size_t>>& s) {
    return std::accumulate(s.begin(), s.end(), std::size_t{0}, [](std::size_t a, const auto& v) { return a + v.size(); });
  };
  EXPECT_EQ(count(small), 100u);
  EXPECT_EQ(count(large), 500u);
  EXPECT_EQ(all, starts);
  for (std::size_t s = 0; s < starts.size(); ++s) {
    EXPECT_TRUE(std::is_sorted(large[s].begin(), large[s].end()));
    const std::set<std::size_t> in_large(large[s].begin(), large[s].end());
    for (std::size_t k0 : small[s]) EXPECT_TRUE(in_large.count(k0)) << "sequence " << s << " start " << k0;
    // Even: each sequence's share of 500 is 500 * (s + 1) / 10; binomial sd < 11.
    EXPECT_NEAR(double(large[s].size()), 50.0 * (s + 1), 40.0) << s;
  }
  auto other_seed = starts;
  keepRandomSubset(other_seed, 4000, 8, 2);
  EXPECT_NE(other_seed, large);
}

}  // namespace
}  // namespace ssf::learned
