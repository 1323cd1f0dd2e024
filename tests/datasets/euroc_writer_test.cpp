// writeEurocAsl: what is written reads back as the same Sequence (exact numbers,
// identical pixels), written atomically.
#include <filesystem>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "ssf/datasets/euroc.h"
#include "ssf/core/input_error.h"
#include "test_data.h"

namespace fs = std::filesystem;

namespace ssf {
namespace {

constexpr int kWidth = 64;
constexpr int kHeight = 48;

/// Deterministic pixels that differ per camera and frame.
cv::Mat testImage(std::size_t camera, std::size_t frame) {
  cv::Mat image(kHeight, kWidth, CV_8UC1);
  for (int r = 0; r < kHeight; ++r) {
    for (int c = 0; c < kWidth; ++c) {
      image.at<std::uint8_t>(r, c) = static_cast<std::uint8_t>((r * 7 + c * 3 + 31 * camera + 17 * frame) % 256);
    }
  }
  return image;
}

Sequence makeSequence(bool full_ground_truth) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> normal(0.0, 1.0);
  auto vec = [&] { return Eigen::Vector3d(normal(rng), normal(rng), normal(rng)); };
  Sequence sequence;
  sequence.name = "synthetic";
  for (int c = 0; c < 2; ++c) {
    CameraStream camera;
    camera.calibration.name = "cam" + std::to_string(c);
    camera.calibration.intrinsics.width = kWidth;
    camera.calibration.intrinsics.height = kHeight;
    camera.calibration.intrinsics.fx = 40.0 + normal(rng);
    camera.calibration.intrinsics.fy = 41.0 + normal(rng);
    camera.calibration.intrinsics.cx = 31.5 + normal(rng);
    camera.calibration.intrinsics.cy = 23.5 + normal(rng);
    camera.calibration.intrinsics.distortion = c == 0 ? DistortionModel::kRadialTangential : DistortionModel::kEquidistant;
    camera.calibration.intrinsics.coeffs = {0.1 * normal(rng), 0.01 * normal(rng), 1e-3 * normal(rng), 1e-4 * normal(rng)};
    camera.calibration.T_B_C = SE3(Eigen::Quaterniond(normal(rng), normal(rng), normal(rng), normal(rng)), vec());
    camera.calibration.time_offset_ns = c == 0 ? 0 : 1'234'567;
    for (int k = 0; k < 4; ++k) camera.frames.push_back({1'403'715'273'262'142'976 + k * 50'000'128 + c, ""});
    sequence.cameras.push_back(camera);
  }
  sequence.imu_calibration.noise.gyro_noise_density = 1.0 / 3.0 * 1e-4;
  for (int i = 0; i < 50; ++i) {
    sequence.imu.push_back({1'403'715'273'262'142'976 + i * 5'000'064, vec(), 9.81 * vec()});
  }
  for (int i = 0; i < 10; ++i) {
    GroundTruthState state;
    state.t_ns = 1'403'715'273'262'142'976 + i * 25'000'000;
    state.T_W_B = SE3(Eigen::Quaterniond(normal(rng), normal(rng), normal(rng), normal(rng)), vec());
    if (full_ground_truth || i != 3) {
      state.v_W = vec();
      state.gyro_bias = 0.01 * vec();
      state.accel_bias = 0.1 * vec();
    }
    sequence.ground_truth.push_back(state);
  }
  return sequence;
}

void expectSameCalibration(const CameraCalibration& a, const CameraCalibration& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.rate_hz, b.rate_hz);
  EXPECT_EQ(a.intrinsics.width, b.intrinsics.width);
  EXPECT_EQ(a.intrinsics.height, b.intrinsics.height);
  EXPECT_EQ(a.intrinsics.fx, b.intrinsics.fx);
  EXPECT_EQ(a.intrinsics.fy, b.intrinsics.fy);
  EXPECT_EQ(a.intrinsics.cx, b.intrinsics.cx);
  EXPECT_EQ(a.intrinsics.cy, b.intrinsics.cy);
  EXPECT_EQ(a.intrinsics.distortion, b.intrinsics.distortion);
  EXPECT_EQ(a.intrinsics.coeffs, b.intrinsics.coeffs);
  EXPECT_EQ(a.time_offset_ns, b.time_offset_ns);
  EXPECT_EQ(a.T_B_C.translation(), b.T_B_C.translation());
  // sensor.yaml stores the rotation as a matrix: quaternion -> matrix -> quaternion costs a few ulps.
  EXPECT_LT(a.T_B_C.rotation().angularDistance(b.T_B_C.rotation()), 1e-15);
}

void expectSameSignals(const Sequence& a, const Sequence& b) {
  ASSERT_EQ(a.imu.size(), b.imu.size());
  for (std::size_t i = 0; i < a.imu.size(); ++i) {
    EXPECT_EQ(a.imu[i].t_ns, b.imu[i].t_ns);
    EXPECT_EQ(a.imu[i].gyro, b.imu[i].gyro) << i;
    EXPECT_EQ(a.imu[i].accel, b.imu[i].accel) << i;
  }
  EXPECT_EQ(a.imu_calibration.noise.gyro_noise_density, b.imu_calibration.noise.gyro_noise_density);
  EXPECT_EQ(a.imu_calibration.noise.rate_hz, b.imu_calibration.noise.rate_hz);
  ASSERT_EQ(a.ground_truth.size(), b.ground_truth.size());
  for (std::size_t i = 0; i < a.ground_truth.size(); ++i) {
    const GroundTruthState& x = a.ground_truth[i];
    const GroundTruthState& y = b.ground_truth[i];
    EXPECT_EQ(x.t_ns, y.t_ns);
    EXPECT_EQ(x.T_W_B.translation(), y.T_W_B.translation());
    // SE3 normalizes the (already unit) quaternion once more on reading: a few ulps.
    EXPECT_LE((x.T_W_B.rotation().coeffs() - y.T_W_B.rotation().coeffs()).cwiseAbs().maxCoeff(), 4e-16) << i;
    EXPECT_EQ(x.v_W, y.v_W);
    EXPECT_EQ(x.gyro_bias, y.gyro_bias);
    EXPECT_EQ(x.accel_bias, y.accel_bias);
  }
}

TEST(EurocWriter, RoundTripGivesTheSameSequence) {
  const Sequence original = makeSequence(true);
  const fs::path out = test::makeTempDir("euroc_write") / "written";
  std::vector<std::pair<std::size_t, std::size_t>> progress;
  writeEurocAsl(original, out, testImage, [&](std::size_t done, std::size_t total) { progress.emplace_back(done, total); });

  const Sequence back = readEurocAsl(out);
  EXPECT_EQ(back.name, "written");
  ASSERT_EQ(back.cameras.size(), original.cameras.size());
  for (std::size_t c = 0; c < back.cameras.size(); ++c) {
    expectSameCalibration(back.cameras[c].calibration, original.cameras[c].calibration);
    ASSERT_EQ(back.cameras[c].frames.size(), original.cameras[c].frames.size());
    for (std::size_t k = 0; k < back.cameras[c].frames.size(); ++k) {
      const FrameRef& frame = back.cameras[c].frames[k];
      EXPECT_EQ(frame.t_ns, original.cameras[c].frames[k].t_ns);
      EXPECT_EQ(fs::path(frame.image_path).filename(), std::to_string(frame.t_ns) + ".png");
      const cv::Mat pixels = back.cameras[c].loadImage(k);
      ASSERT_EQ(pixels.size(), cv::Size(kWidth, kHeight));
      EXPECT_EQ(cv::countNonZero(pixels != testImage(c, k)), 0) << "camera " << c << " frame " << k;
    }
  }
  expectSameSignals(original, back);
  ASSERT_TRUE(back.ground_truth[3].v_W.has_value());

  ASSERT_EQ(progress.size(), 8u);
  for (std::size_t i = 0; i < progress.size(); ++i) EXPECT_EQ(progress[i], std::make_pair(i + 1, std::size_t{8}));

  // Writing what was read (no image source: the PNGs are copied) gives the same again.
  const fs::path again = out.parent_path() / "again";
  writeEurocAsl(back, again, {});
  const Sequence back_again = readEurocAsl(again);
  expectSameSignals(back, back_again);
  EXPECT_EQ(cv::countNonZero(back_again.cameras[1].loadImage(2) != testImage(1, 2)), 0);
}

TEST(EurocWriter, WritesPoseOnlyGroundTruthWhenAStateLacksVelocity) {
  const Sequence original = makeSequence(false);
  const fs::path out = test::makeTempDir("euroc_write_pose_only") / "out";
  writeEurocAsl(original, out, testImage);
  const Sequence back = readEurocAsl(out);
  ASSERT_EQ(back.ground_truth.size(), original.ground_truth.size());
  for (const GroundTruthState& state : back.ground_truth) {
    EXPECT_FALSE(state.v_W.has_value());
    EXPECT_FALSE(state.gyro_bias.has_value());
  }
  EXPECT_EQ(back.ground_truth[5].T_W_B.translation(), original.ground_truth[5].T_W_B.translation());
}

// An estimator's states (ssf run --states) in the ground-truth layout read back exactly
// as ground truth, velocity and biases included.
TEST(EurocWriter, StateCsvReadsBackAsGroundTruth) {
  Sequence sequence = makeSequence(true);
  const fs::path out = test::makeTempDir("euroc_write_states") / "out";
  writeEurocAsl(sequence, out, testImage);
  for (GroundTruthState& state : sequence.ground_truth) {   // different from what writeEurocAsl wrote
    *state.v_W *= 2.0;
    *state.accel_bias += Eigen::Vector3d(0.5, 0.0, -0.25);
  }
  writeStateCsv(sequence.ground_truth, out / "mav0" / "state_groundtruth_estimate0" / "data.csv");
  expectSameSignals(sequence, readEurocAsl(out));
  const auto entries = fs::directory_iterator(out / "mav0" / "state_groundtruth_estimate0");
  EXPECT_EQ(std::distance(fs::begin(entries), fs::end(entries)), 1);   // no temporary left beside it
}

TEST(EurocWriter, RefusesAnExistingOutput) {
  const fs::path out = test::makeTempDir("euroc_write_exists");
  try {
    writeEurocAsl(makeSequence(true), out, testImage);
    ADD_FAILURE() << "expected ssf::InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(fs::path(e.file()), out);
  }
  EXPECT_TRUE(fs::is_empty(out));
}

TEST(EurocWriter, LeavesNothingBehindWhenAnImageIsMissing) {
  const fs::path parent = test::makeTempDir("euroc_write_fail");
  const fs::path out = parent / "out";
  const ImageSource failing = [](std::size_t camera, std::size_t frame) {
    return camera == 1 && frame == 2 ? cv::Mat() : testImage(camera, frame);
  };
  EXPECT_THROW(writeEurocAsl(makeSequence(true), out, failing), InputError);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(fs::is_empty(parent));  // the temporary folder is gone too
}

}  // namespace
}  // namespace ssf
