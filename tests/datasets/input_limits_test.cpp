// Plausibility limits on dataset input (issue 22): IMU readings beyond the sensor's
// range or the generous physical bounds, images of the wrong size or undecodable,
// header-only streams, non-finite poses on output. Each error names file, line, field.
#include <filesystem>
#include <functional>
#include <limits>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "euroc_fixture.h"
#include "ssf/datasets/atomic_output.h"
#include "ssf/datasets/euroc.h"
#include "ssf/datasets/imu_limits.h"
#include "ssf/datasets/sensor_yaml.h"
#include "ssf/datasets/trajectory.h"
#include "ssf/core/input_error.h"
#include "expect_input_error.h"

namespace fs = std::filesystem;

namespace ssf {
namespace {

using test::EurocFixture;

using test::captureInputError;
using test::expectReadError;

// --- IMU readings ------------------------------------------------------------------

TEST(ImuLimits, RefusesAnAccelerationOf1e300) {
  EurocFixture fixture;
  fixture.imu_rows[2] = "1010000000,0.012,-0.022,0.032,1e300,0.12,-0.22";
  fixture.write("limits_accel_1e300");
  expectReadError(fixture, fixture.imuCsv(), 4, "a_RS_S_x", "beyond +-490.3325 m/s^2");
}

TEST(ImuLimits, RefusesAUnitMixUpOf1e4) {
  EurocFixture fixture;
  fixture.imu_rows[3] = "1015000000,0.013,-0.023,0.033,9.78,0.13,-1e4";
  fixture.write("limits_accel_1e4");
  expectReadError(fixture, fixture.imuCsv(), 5, "a_RS_S_z", "unit mix-up");
}

TEST(ImuLimits, RefusesAnAngularRateBeyond50RadPerSecond) {
  EurocFixture fixture;
  fixture.imu_rows[0] = "1000000000,0.01,-60,0.03,9.81,0.1,-0.2";
  fixture.write("limits_gyro_60");
  expectReadError(fixture, fixture.imuCsv(), 2, "w_RS_S_y", "angular rate -60 rad/s");
}

TEST(ImuLimits, AcceptsReadingsAtTheBound) {
  EurocFixture fixture;
  fixture.imu_rows[0] = "1000000000,50,-50,0.03,490.3325,-490.3325,-0.2";
  fixture.write("limits_at_bound");
  EXPECT_EQ(readEurocAsl(fixture.root).imu.size(), 5u);
}

TEST(ImuLimits, UsesTheRangeTheSensorYamlStates) {
  EurocFixture fixture;
  fixture.imu_rows[1] = "1005000000,0.011,-0.021,0.031,9.8,0.11,-170";  // 17 g: beyond a 16 g part
  fixture.write("limits_sensor_range");
  EurocFixture::writeFile(fixture.mav0 / "imu0" / "sensor.yaml", std::string(test::kImuSensorYaml) +
                                                                     "accelerometer_range: 156.9064  # 16 g\n"
                                                                     "gyroscope_range: 34.9066  # 2000 deg/s\n");
  expectReadError(fixture, fixture.imuCsv(), 3, "a_RS_S_z", "the accelerometer_range its sensor.yaml states");
}

TEST(ImuLimits, RangeKeysMustBePositive) {
  const std::string text = std::string(test::kImuSensorYaml) + "gyroscope_range: -1\n";
  const InputError e = captureInputError([&] { parseImuLimits(text, "imu0/sensor.yaml"); });
  EXPECT_EQ(e.field(), "gyroscope_range") << e.what();
  EXPECT_GT(e.line(), 0) << e.what();
  const ImuLimits defaults = parseImuLimits(test::kImuSensorYaml, "imu0/sensor.yaml");
  EXPECT_DOUBLE_EQ(defaults.accel_mps2, kDefaultAccelLimit);
  EXPECT_DOUBLE_EQ(defaults.gyro_radps, kDefaultGyroLimit);
  EXPECT_FALSE(defaults.accel_from_sensor);
}

// --- header-only streams: both errors naming their file ------------------------------

TEST(HeaderOnlyStreams, CameraCsvIsAnErrorLikeTheImuCsv) {
  EurocFixture fixture;
  fixture.camera_rows.clear();
  fixture.write("limits_camera_header_only");
  expectReadError(fixture, fixture.cameraCsv(), 0, "", "no image rows");
  EurocFixture imu;
  imu.imu_rows.clear();
  imu.write("limits_imu_header_only");
  expectReadError(imu, imu.imuCsv(), 0, "", "no IMU samples");
}

// --- images ------------------------------------------------------------------------

/// The fixture with real PNGs of `width` x `height` (the calibration says 752x480).
Sequence withImages(EurocFixture& fixture, const std::string& tag, int width, int height) {
  fixture.write(tag);
  for (const std::string& row : fixture.camera_rows) {
    const fs::path png = fixture.mav0 / "cam0" / "data" / row.substr(row.find(',') + 1);
    cv::imwrite(png.string(), cv::Mat(height, width, CV_8UC1, cv::Scalar(100)));
  }
  return readEurocAsl(fixture.root);
}

TEST(ImageChecks, RefusesAnImageOfAnotherSizeNamingTheFile) {
  EurocFixture fixture;
  const Sequence sequence = withImages(fixture, "limits_image_size", 640, 480);
  const InputError e = captureInputError([&] { sequence.cameras[0].loadImage(1); });
  EXPECT_EQ(e.file(), sequence.cameras[0].frames[1].image_path) << e.what();
  EXPECT_NE(e.problem().find("640x480 pixels but the calibration of cam0 says 752x480"), std::string::npos) << e.what();
}

TEST(ImageChecks, LoadsTheCalibratedSizeInGreyOrColour) {
  EurocFixture fixture;
  const Sequence sequence = withImages(fixture, "limits_image_ok", 752, 480);
  EXPECT_EQ(sequence.cameras[0].loadImage(0).channels(), 1);
  EXPECT_EQ(sequence.cameras[0].loadImage(0, true).channels(), 3);
}

TEST(ImageChecks, RefusesATruncatedImageNamingTheFile) {
  EurocFixture fixture;
  const Sequence sequence = withImages(fixture, "limits_image_truncated", 752, 480);
  const fs::path png = sequence.cameras[0].frames[2].image_path;
  fs::resize_file(png, fs::file_size(png) / 3);
  const InputError e = captureInputError([&] { sequence.cameras[0].loadImage(2); });
  EXPECT_EQ(fs::path(e.file()), png) << e.what();
  EXPECT_NE(e.problem().find("could not be decoded"), std::string::npos) << e.what();
}

// --- outputs -------------------------------------------------------------------------

TEST(OutputChecks, NeverWritesANonFinitePose) {
  const fs::path out = test::makeTempDir("limits_nan_pose") / "trajectory.txt";
  Trajectory trajectory = {{1'000'000'000, SE3()}, {1'050'000'000, SE3()}};
  trajectory[1].T_W_B = SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(std::nan(""), 0, 0));
  const InputError e = captureInputError([&] { writeTrajectory(trajectory, out, TrajectoryFormat::kTum); });
  EXPECT_EQ(fs::path(e.file()), out) << e.what();
  EXPECT_NE(e.problem().find("pose 2 of 2 (t = 1.050000000 s) is not finite"), std::string::npos) << e.what();
  EXPECT_FALSE(fs::exists(out));
}

TEST(OutputChecks, NeverWritesANonFiniteState) {
  const fs::path out = test::makeTempDir("limits_nan_state") / "states.csv";
  GroundTruthState state;
  state.t_ns = 5;
  state.v_W = Eigen::Vector3d(0, std::numeric_limits<double>::infinity(), 0);
  const InputError e = captureInputError([&] { writeStateCsv({state}, out); });
  EXPECT_NE(e.problem().find("not finite"), std::string::npos) << e.what();
  EXPECT_FALSE(fs::exists(out));
}

TEST(OutputChecks, RefusesAFolderOrAPathUnderAFileBeforeAnyWork) {
  const fs::path dir = test::makeTempDir("limits_outputs");
  const InputError folder = captureInputError([&] { requireWritableFile(dir, "--out"); });
  EXPECT_EQ(folder.field(), "--out");
  EXPECT_NE(folder.problem().find("is a folder"), std::string::npos) << folder.what();
  EurocFixture::writeFile(dir / "plain", "x");
  const InputError under_file = captureInputError([&] { requireWritableFile(dir / "plain" / "d.json", "--diagnostics"); });
  EXPECT_EQ(under_file.field(), "--diagnostics");
  EXPECT_NE(under_file.problem().find("is not a folder"), std::string::npos) << under_file.what();
  EXPECT_NO_THROW(requireWritableFile(dir / "new" / "deeper" / "t.txt", "--out"));
}

}  // namespace
}  // namespace ssf
