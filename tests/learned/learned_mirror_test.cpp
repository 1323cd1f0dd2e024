// Left-right mirror augmentation: the mirrored motion must reproduce the flipped image
// geometry, its IMU window must integrate to the mirrored motion, and the training
// sample must carry all three.
#include <random>

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "learned_test_support.h"
#include "mirror_augmentation.h"
#include "preprocessing.h"
#include "ssf/datasets/dataset.h"
#include "ssf/core/so3.h"
#include "training_data.h"

namespace ssf::learned {
namespace {

using test::randomPose;

SE3 poseOf(const std::array<float, 6>& target) {
  return SE3(so3::expQuat(Eigen::Vector3d(target[3], target[4], target[5])),
             Eigen::Vector3d(target[0], target[1], target[2]));
}

std::array<float, 6> targetOf(const SE3& T) {
  const Eigen::Vector3d r = so3::log(T.rotation());
  return {static_cast<float>(T.translation().x()), static_cast<float>(T.translation().y()),
          static_cast<float>(T.translation().z()), static_cast<float>(r.x()),
          static_cast<float>(r.y()), static_cast<float>(r.z())};
}

// A flipped image shows each point at the negated normalized x: the mirrored body motion,
// taken through the extrinsic to the camera, must move the x-mirrored point there.
TEST(MirrorAugmentation, MirroredMotionProjectsPointsWhereTheFlippedImageShowsThem) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const SE3 T_B_C = randomPose(rng, 2.0, 0.4);  // any extrinsic, lever arm included
    const SE3 T_body = randomPose(rng, 0.2, 0.5);
    const MirrorAugmentation mirror(T_B_C);
    const SE3 T_body_mirrored = poseOf(mirror.mirrorTarget(targetOf(T_body)));
    const SE3 T_cam = T_B_C.inverse() * T_body * T_B_C;
    const SE3 T_cam_mirrored = T_B_C.inverse() * T_body_mirrored * T_B_C;
    for (int p = 0; p < 10; ++p) {
      const Eigen::Vector3d P(u(rng), u(rng), 4.0 + u(rng));  // in the previous camera
      const Eigen::Vector3d P_mirrored(-P.x(), P.y(), P.z());
      const Eigen::Vector3d seen = T_cam.inverse() * P;
      const Eigen::Vector3d seen_mirrored = T_cam_mirrored.inverse() * P_mirrored;
      EXPECT_NEAR(seen_mirrored.x() / seen_mirrored.z(), -seen.x() / seen.z(), 1e-5);
      EXPECT_NEAR(seen_mirrored.y() / seen_mirrored.z(), seen.y() / seen.z(), 1e-5);
    }
  }
}

TEST(MirrorAugmentation, MirroringTwiceGivesTheOriginal) {
  std::mt19937 rng(4);
  const MirrorAugmentation mirror(randomPose(rng, 2.0, 0.4));
  const std::array<float, 6> target = targetOf(randomPose(rng, 0.3, 0.5));
  const std::array<float, 6> twice = mirror.mirrorTarget(mirror.mirrorTarget(target));
  for (int c = 0; c < 6; ++c) EXPECT_NEAR(twice[c], target[c], 1e-6);
  std::vector<float> window = {0.1f, -0.2f, 0.3f, 1.0f, 2.0f, 9.8f, 0.05f};
  const std::vector<float> original = window;
  mirror.mirrorImuWindow(window, 7);
  EXPECT_FLOAT_EQ(window[6], 0.05f);  // the window length is not a direction
  EXPECT_GT(std::abs(window[0] - original[0]) + std::abs(window[1] - original[1]), 0.01);
  mirror.mirrorImuWindow(window, 7);
  for (std::size_t c = 0; c < window.size(); ++c) EXPECT_NEAR(window[c], original[c], 1e-6);
}

// Kinematics by hand, the camera centre on the body's mirror plane (no lever arm):
// constant rate w for dt turns by exp(w dt); from rest, specific force f with gravity g
// in the mirror plane moves (f + g) dt^2 / 2. The mirrored IMU must give the mirrored motion.
TEST(MirrorAugmentation, MirroredImuIntegratesToTheMirroredMotion) {
  // Car-like rig: camera z forward = body x, camera x = -body y; centre above the body origin.
  Eigen::Matrix3d R_B_C;
  R_B_C << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  const MirrorAugmentation mirror(SE3(R_B_C, Eigen::Vector3d(0.3, 0.0, 0.65)));
  EXPECT_TRUE(mirror.bodyReflection().isApprox(Eigen::Vector3d(1, -1, 1).asDiagonal().toDenseMatrix()));
  const double dt = 0.1;
  const Eigen::Vector3d w(0.02, -0.05, 0.4), f(1.5, 0.7, 9.6), g(0.3, 0.0, -9.8);
  std::vector<float> imu = {float(w.x()), float(w.y()), float(w.z()), float(f.x()), float(f.y()), float(f.z()), 0.1f};
  mirror.mirrorImuWindow(imu, 7);
  const Eigen::Vector3d w_m(imu[0], imu[1], imu[2]), f_m(imu[3], imu[4], imu[5]);

  const std::array<float, 6> turn = mirror.mirrorTarget(targetOf(SE3(so3::expQuat(w * dt), Eigen::Vector3d::Zero())));
  const Eigen::Quaterniond turn_from_gyro = so3::expQuat(w_m * dt);
  EXPECT_NEAR(poseOf(turn).rotation().angularDistance(turn_from_gyro), 0.0, 1e-6);

  const Eigen::Vector3d move = 0.5 * (f + g) * dt * dt;
  const std::array<float, 6> moved = mirror.mirrorTarget(targetOf(SE3(Eigen::Quaterniond::Identity(), move)));
  const Eigen::Vector3d move_from_accel = 0.5 * (f_m + g) * dt * dt;
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(moved[c], move_from_accel[c], 1e-6);
  EXPECT_NEAR(moved[1], -move.y(), 1e-6);  // the lateral axis flips
}

// On simulated data: flipped bytes, the mirrored target, and a mirrored gyro window that
// integrates to the mirrored rotation as the original integrates to the original.
TEST(TrainingData, MirroredSubsequenceFlipsImagesTargetsAndImu) {
  const NetworkConfig network = test::tinyNetwork(FusionVariant::kSoft);
  const TrainingSequence sequence(test::tinySequence(), network);
  const Sequence raw = readDataset(test::tinySequence());
  const MirrorAugmentation mirror(raw.cameras[0].calibration.T_B_C, raw.imu_calibration.T_B_I);
  Batch plain, mirrored;
  sequence.appendSubsequence(5, 3, nullptr, false, plain);
  sequence.appendSubsequence(5, 3, nullptr, true, mirrored);
  ASSERT_EQ(plain.images.size(), mirrored.images.size());
  const int w = network.visual.image_width, h = network.visual.image_height;
  for (std::size_t plane = 0; plane < plain.images.size() / (w * h); ++plane) {
    const cv::Mat a(h, w, CV_8U, plain.images.data() + plane * w * h);
    const cv::Mat b(h, w, CV_8U, mirrored.images.data() + plane * w * h);
    cv::Mat flipped;
    cv::flip(a, flipped, 1);
    ASSERT_EQ(cv::norm(flipped, b, cv::NORM_INF), 0.0) << "plane " << plane;
  }
  const int n = network.inertial.window_samples;
  for (int i = 0; i < 3; ++i) {
    std::array<float, 6> target;
    std::copy_n(plain.targets.begin() + i * 6, 6, target.begin());
    const std::array<float, 6> expected = mirror.mirrorTarget(target);
    for (int c = 0; c < 6; ++c) EXPECT_FLOAT_EQ(mirrored.targets[i * 6 + c], expected[c]);
    // Rotation from the resampled gyro (rectangle rule over the window length).
    auto integrate = [&](const Batch& batch) {
      const float* window = batch.imu.data() + static_cast<std::size_t>(i) * n * kImuChannels;
      const double step = window[6] / n;
      Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
      for (int s = 0; s < n; ++s) {
        const float* sample = window + s * kImuChannels;
        q = q * so3::expQuat(step * Eigen::Vector3d(sample[0], sample[1], sample[2]));
      }
      return q;
    };
    const Eigen::Quaterniond plain_rotation = poseOf(target).rotation();
    const double plain_error = plain_rotation.angularDistance(integrate(plain));
    const double mirrored_error = poseOf(expected).rotation().angularDistance(integrate(mirrored));
    EXPECT_NEAR(mirrored_error, plain_error, 1e-5);
    EXPECT_LT(plain_error, 0.2 * plain_rotation.angularDistance(Eigen::Quaterniond::Identity()) + 1e-4);
  }
}

}  // namespace
}  // namespace ssf::learned
