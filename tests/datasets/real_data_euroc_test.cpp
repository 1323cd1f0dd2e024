// The EuRoC reader on the real excerpts of ../shared/data (skipped when absent):
// counts, rates, calibration against the files' text, a write/read round trip, and
// gyro integration with the ground-truth bias tracking the ground-truth attitude.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "ssf/datasets/euroc.h"
#include "ssf/datasets/sequence_stats.h"
#include "ssf/core/so3.h"
#include "test_data.h"

namespace fs = std::filesystem;

namespace ssf {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

fs::path euroc(const std::string& name) { return test::sharedDataDir() / "euroc" / name; }

TEST(RealDataEuroc, V101ExcerptStreamsAndCalibration) {
  SSF_REQUIRE_SHARED_DATA("euroc/V1_01_easy_excerpt");
  const Sequence sequence = readEurocAsl(euroc("V1_01_easy_excerpt"));
  EXPECT_EQ(sequence.name, "V1_01_easy_excerpt");
  const SequenceStats stats = computeSequenceStats(sequence);

  ASSERT_EQ(sequence.cameras.size(), 1u);
  EXPECT_EQ(stats.cameras[0].count, 95u);
  EXPECT_NEAR(stats.cameras[0].median_rate_hz, 20.0, 1e-3);
  EXPECT_EQ(stats.cameras[0].gap_count, 0u);
  EXPECT_NEAR(stats.cameras[0].duration_s, 4.7, 1e-3);

  EXPECT_EQ(stats.imu.count, 29120u);
  EXPECT_NEAR(stats.imu.median_rate_hz, 200.0, 1e-2);
  EXPECT_NEAR(stats.imu.duration_s, 145.6, 0.01);
  EXPECT_EQ(stats.imu.gap_count, 0u);

  ASSERT_TRUE(stats.ground_truth.has_value());
  EXPECT_EQ(stats.ground_truth->count, 2895u);
  EXPECT_NEAR(stats.ground_truth->median_rate_hz, 20.0, 1e-3);
  ASSERT_FALSE(stats.coverage.empty());
  EXPECT_NEAR(stats.coverage[1].fraction, 1.0, 1e-12);  // the 95 images lie inside the ground truth

  // First rows of imu0/data.csv and state_groundtruth_estimate0/data.csv, as printed there.
  EXPECT_EQ(sequence.imu[0].t_ns, 1403715273262142976);
  EXPECT_EQ(sequence.imu[0].gyro, Eigen::Vector3d(-0.0020943951023931952, 0.017453292519943295, 0.07749261878854824));
  EXPECT_EQ(sequence.imu[0].accel, Eigen::Vector3d(9.0874956666666655, 0.13075533333333333, -3.6938381666666662));
  const GroundTruthState& gt0 = sequence.ground_truth[0];
  EXPECT_EQ(gt0.t_ns, 1403715273262142976);
  EXPECT_EQ(gt0.T_W_B.translation(), Eigen::Vector3d(0.878895, 2.1834, 0.948427));
  ASSERT_TRUE(gt0.gyro_bias.has_value());
  EXPECT_EQ(*gt0.gyro_bias, Eigen::Vector3d(-0.00224703, 0.0215352, 0.0770299));

  // cam0/sensor.yaml.
  const CameraCalibration& cam = sequence.cameras[0].calibration;
  EXPECT_EQ(cam.intrinsics.width, 752);
  EXPECT_EQ(cam.intrinsics.height, 480);
  EXPECT_EQ(cam.intrinsics.fx, 458.654);
  EXPECT_EQ(cam.intrinsics.fy, 457.296);
  EXPECT_EQ(cam.intrinsics.cx, 367.215);
  EXPECT_EQ(cam.intrinsics.cy, 248.375);
  EXPECT_EQ(cam.intrinsics.distortion, DistortionModel::kRadialTangential);
  EXPECT_EQ(cam.intrinsics.coeffs, (std::vector<double>{-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05}));
  EXPECT_EQ(cam.rate_hz, 20.0);
  const Eigen::Matrix4d T = cam.T_B_C.matrix();
  const double first_row[4] = {0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975};
  for (int c = 0; c < 4; ++c) EXPECT_NEAR(T(0, c), first_row[c], 1e-9) << c;  // re-orthonormalized rotation
  EXPECT_EQ(cam.T_B_C.translation(), Eigen::Vector3d(-0.0216401454975, -0.064676986768, 0.00981073058949));

  // imu0/sensor.yaml.
  const ImuNoise& noise = sequence.imu_calibration.noise;
  EXPECT_EQ(noise.rate_hz, 200.0);
  EXPECT_EQ(noise.gyro_noise_density, 1.6968e-04);
  EXPECT_EQ(noise.gyro_random_walk, 1.9393e-05);
  EXPECT_EQ(noise.accel_noise_density, 2.0e-3);
  EXPECT_EQ(noise.accel_random_walk, 3.0e-3);

  // Images are listed, and load on demand.
  const cv::Mat image = sequence.cameras[0].loadImage(94);
  EXPECT_EQ(image.cols, 752);
  EXPECT_EQ(image.rows, 480);
}

TEST(RealDataEuroc, V102MediumRates) {
  SSF_REQUIRE_SHARED_DATA("euroc/V1_02_medium_imu_gt");
  const Sequence sequence = readEurocAsl(euroc("V1_02_medium_imu_gt"));
  const SequenceStats stats = computeSequenceStats(sequence);
  EXPECT_TRUE(sequence.cameras.empty());
  EXPECT_NEAR(stats.imu.median_rate_hz, 200.0, 1e-2);
  EXPECT_NEAR(stats.imu.duration_s, 85.5, 0.01);
  ASSERT_TRUE(stats.ground_truth.has_value());
  EXPECT_NEAR(stats.ground_truth->median_rate_hz, 200.0, 1e-2);
  EXPECT_NEAR(stats.ground_truth->duration_s, 83.5, 0.01);
  ASSERT_FALSE(sequence.ground_truth.empty());
  EXPECT_TRUE(sequence.ground_truth.back().v_W.has_value());
  EXPECT_TRUE(sequence.ground_truth.back().accel_bias.has_value());
}

TEST(RealDataEuroc, WriteReadRoundTripOfTheExcerpt) {
  SSF_REQUIRE_SHARED_DATA("euroc/V1_01_easy_excerpt");
  const Sequence original = readEurocAsl(euroc("V1_01_easy_excerpt"));
  const fs::path dir = test::makeTempDir("real_euroc_round_trip");
  writeEurocAsl(original, dir / "V1_01_copy", {});  // no image source: the PNGs are copied
  const Sequence back = readEurocAsl(dir / "V1_01_copy");
  ASSERT_EQ(back.imu.size(), original.imu.size());
  for (std::size_t i = 0; i < back.imu.size(); ++i) {
    ASSERT_EQ(back.imu[i].t_ns, original.imu[i].t_ns);
    ASSERT_EQ(back.imu[i].gyro, original.imu[i].gyro) << i;
    ASSERT_EQ(back.imu[i].accel, original.imu[i].accel) << i;
  }
  ASSERT_EQ(back.ground_truth.size(), original.ground_truth.size());
  for (std::size_t i = 0; i < back.ground_truth.size(); ++i) {
    ASSERT_EQ(back.ground_truth[i].t_ns, original.ground_truth[i].t_ns);
    ASSERT_EQ(back.ground_truth[i].T_W_B.translation(), original.ground_truth[i].T_W_B.translation());
    ASSERT_LT(back.ground_truth[i].T_W_B.rotation().angularDistance(original.ground_truth[i].T_W_B.rotation()), 1e-15);
    ASSERT_EQ(back.ground_truth[i].v_W, original.ground_truth[i].v_W);
    ASSERT_EQ(back.ground_truth[i].gyro_bias, original.ground_truth[i].gyro_bias);
  }
  ASSERT_EQ(back.cameras.size(), 1u);
  ASSERT_EQ(back.cameras[0].frames.size(), 95u);
  EXPECT_EQ(back.cameras[0].frames[40].t_ns, original.cameras[0].frames[40].t_ns);
  EXPECT_EQ(cv::countNonZero(back.cameras[0].loadImage(40) != original.cameras[0].loadImage(40)), 0);
  EXPECT_EQ(back.cameras[0].calibration.intrinsics.coeffs, original.cameras[0].calibration.intrinsics.coeffs);
  fs::remove_all(dir);  // 34 MB of images
}

// --- gyro integration against ground-truth attitude --------------------------------

/// Ground-truth attitude (SLERP) and gyro bias (linear) at time t inside the ground truth.
struct GroundTruthAt {
  Eigen::Quaterniond q_W_B;
  Eigen::Vector3d gyro_bias;
};

GroundTruthAt groundTruthAt(const std::vector<GroundTruthState>& gt, TimestampNs t) {
  const auto after = std::lower_bound(gt.begin(), gt.end(), t,
                                      [](const GroundTruthState& s, TimestampNs value) { return s.t_ns < value; });
  if (after == gt.begin()) return {after->T_W_B.rotation(), *after->gyro_bias};
  const auto before = after - 1;
  const double alpha = static_cast<double>(t - before->t_ns) / static_cast<double>(after->t_ns - before->t_ns);
  return {so3::interpolate(before->T_W_B.rotation(), after->T_W_B.rotation(), alpha),
          (1 - alpha) * *before->gyro_bias + alpha * *after->gyro_bias};
}

/// Attitude error [deg] after integrating omega - b_w from IMU sample `first` for
/// `duration_s`, starting at the ground-truth attitude. Midpoint rule on each IMU interval.
double gyroIntegrationErrorDeg(const Sequence& sequence, std::size_t first, double duration_s, bool use_bias) {
  const std::vector<ImuSample>& imu = sequence.imu;
  const TimestampNs t_end = imu[first].t_ns + secondsToNs(duration_s);
  Eigen::Quaterniond q = groundTruthAt(sequence.ground_truth, imu[first].t_ns).q_W_B;
  std::size_t i = first;
  for (; i + 1 < imu.size() && imu[i + 1].t_ns <= t_end; ++i) {
    const TimestampNs t_mid = imu[i].t_ns + (imu[i + 1].t_ns - imu[i].t_ns) / 2;
    const Eigen::Vector3d bias = use_bias ? groundTruthAt(sequence.ground_truth, t_mid).gyro_bias : Eigen::Vector3d::Zero();
    const Eigen::Vector3d omega = 0.5 * (imu[i].gyro + imu[i + 1].gyro) - bias;
    q = (q * so3::expQuat(omega * nsToSeconds(imu[i + 1].t_ns - imu[i].t_ns))).normalized();
  }
  const Eigen::Quaterniond q_gt = groundTruthAt(sequence.ground_truth, imu[i].t_ns).q_W_B;
  return so3::angle(q_gt.conjugate() * q) * kRadToDeg;
}

TEST(RealDataEuroc, GyroIntegrationWithGroundTruthBiasTracksGroundTruthAttitude) {
  SSF_REQUIRE_SHARED_DATA("euroc/V1_02_medium_imu_gt");
  const Sequence sequence = readEurocAsl(euroc("V1_02_medium_imu_gt"));
  ASSERT_TRUE(sequence.ground_truth.front().gyro_bias.has_value());
  const TimestampNs gt_start = sequence.ground_truth.front().t_ns;
  const TimestampNs gt_end = sequence.ground_truth.back().t_ns;
  // README: with the ground-truth bias about 0.1-0.5 deg over 1-20 s windows; without it
  // about 4.5 deg/s. Measured here (windows every 2.5 s): mean 0.09 / 0.26 / 0.36 / 0.37 deg
  // and worst 0.27 / 0.53 / 0.82 / 0.87 deg for 1 / 5 / 10 / 20 s. Shifting the ground
  // truth by +-5 ms makes both worse, so the streams are aligned as read.
  for (const double duration_s : {1.0, 5.0, 10.0, 20.0}) {
    double sum = 0, worst = 0, sum_without_bias = 0;
    int windows = 0;
    for (TimestampNs t0 = gt_start; t0 + secondsToNs(duration_s + 0.1) < gt_end; t0 += secondsToNs(2.5)) {
      const auto first = static_cast<std::size_t>(
          std::lower_bound(sequence.imu.begin(), sequence.imu.end(), t0,
                           [](const ImuSample& s, TimestampNs value) { return s.t_ns < value; }) -
          sequence.imu.begin());
      const double error = gyroIntegrationErrorDeg(sequence, first, duration_s, true);
      sum += error;
      worst = std::max(worst, error);
      sum_without_bias += gyroIntegrationErrorDeg(sequence, first, duration_s, false);
      ++windows;
    }
    ASSERT_GE(windows, 20) << duration_s;
    EXPECT_LT(sum / windows, 0.5) << "mean error [deg] over " << duration_s << " s windows";
    EXPECT_LT(worst, 1.0) << "worst error [deg] over " << duration_s << " s windows";
    // The bias matters: without it the error is several degrees per second at first (the
    // rotating body mixes its axes later, so the growth is not linear).
    EXPECT_GT(sum_without_bias / windows, 10.0 * sum / windows) << duration_s;
    if (duration_s == 1.0) {
      EXPECT_GT(sum_without_bias / windows, 3.0);
    }
  }
}

}  // namespace
}  // namespace ssf
