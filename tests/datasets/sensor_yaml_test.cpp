// sensor.yaml parsing (EuRoC / Kalibr keys), its errors (file, line, key) and the
// writer's round trip.
#include <functional>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "euroc_fixture.h"
#include "ssf/datasets/sensor_yaml.h"
#include "ssf/core/input_error.h"

namespace ssf {
namespace {

const std::string kFile = "cam0/sensor.yaml";

/// The fixture camera text with the first occurrence of `from` replaced by `to`.
std::string cameraYamlWith(const std::string& from, const std::string& to) {
  std::string text = test::kCameraSensorYaml;
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

std::string imuYamlWith(const std::string& from, const std::string& to) {
  std::string text = test::kImuSensorYaml;
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

void expectCameraError(const std::string& text, std::int64_t line, const std::string& field,
                       const std::string& problem_part) {
  try {
    parseCameraSensorYaml(text, kFile);
    ADD_FAILURE() << "expected ssf::InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), kFile);
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(e.problem().find(problem_part), std::string::npos) << e.what();
  }
}

void expectImuError(const std::string& text, std::int64_t line, const std::string& field,
                    const std::string& problem_part) {
  try {
    parseImuSensorYaml(text, "imu0/sensor.yaml");
    ADD_FAILURE() << "expected ssf::InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "imu0/sensor.yaml");
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(e.problem().find(problem_part), std::string::npos) << e.what();
  }
}

TEST(SensorYaml, ParsesEurocCamera) {
  const CameraCalibration c = parseCameraSensorYaml(test::kCameraSensorYaml, kFile, "cam1");
  EXPECT_EQ(c.name, "cam1");
  EXPECT_EQ(c.rate_hz, 20.0);
  EXPECT_EQ(c.intrinsics.width, 752);
  EXPECT_EQ(c.intrinsics.height, 480);
  EXPECT_EQ(c.intrinsics.fx, 458.654);
  EXPECT_EQ(c.intrinsics.fy, 457.296);
  EXPECT_EQ(c.intrinsics.cx, 367.215);
  EXPECT_EQ(c.intrinsics.cy, 248.375);
  EXPECT_EQ(c.intrinsics.distortion, DistortionModel::kRadialTangential);
  EXPECT_EQ(c.intrinsics.coeffs, (std::vector<double>{-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05}));
  EXPECT_EQ(c.time_offset_ns, 0);
  const double expected[3][4] = {{0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975},
                                 {0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768},
                                 {-0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949}};
  const Eigen::Matrix4d T = c.T_B_C.matrix();
  for (int r = 0; r < 3; ++r) {
    for (int col = 0; col < 4; ++col) {
      // The rotation block is re-orthonormalized; EuRoC's is orthonormal to ~1e-10.
      EXPECT_NEAR(T(r, col), expected[r][col], 1e-9) << r << "," << col;
    }
  }
}

TEST(SensorYaml, ParsesEurocImu) {
  const ImuCalibration c = parseImuSensorYaml(test::kImuSensorYaml, "imu0/sensor.yaml");
  EXPECT_EQ(c.name, "imu0");
  EXPECT_EQ(c.noise.rate_hz, 200.0);
  EXPECT_EQ(c.noise.gyro_noise_density, 1.6968e-04);
  EXPECT_EQ(c.noise.gyro_random_walk, 1.9393e-05);
  EXPECT_EQ(c.noise.accel_noise_density, 2.0e-3);
  EXPECT_EQ(c.noise.accel_random_walk, 3.0e-3);
  EXPECT_TRUE(c.T_B_I.matrix().isIdentity(0.0));
}

TEST(SensorYaml, ReadsKalibrTimeShiftInSeconds) {
  const std::string text = std::string(test::kCameraSensorYaml) + "timeshift_cam_imu: -0.0025\n";
  EXPECT_EQ(parseCameraSensorYaml(text, kFile).time_offset_ns, -2'500'000);
}

TEST(SensorYaml, AcceptsKalibrDistortionNames) {
  const CameraCalibration radtan = parseCameraSensorYaml(cameraYamlWith("radial-tangential", "radtan"), kFile);
  EXPECT_EQ(radtan.intrinsics.distortion, DistortionModel::kRadialTangential);
  const CameraCalibration equidistant =
      parseCameraSensorYaml(cameraYamlWith("radial-tangential", "equidistant"), kFile);
  EXPECT_EQ(equidistant.intrinsics.distortion, DistortionModel::kEquidistant);
  EXPECT_EQ(equidistant.intrinsics.coeffs.size(), 4u);
  const CameraCalibration none = parseCameraSensorYaml(
      cameraYamlWith("distortion_model: radial-tangential\ndistortion_coefficients: [-0.28340811, 0.07395907, "
                     "0.00019359, 1.76187114e-05]",
                     "distortion_model: none"),
      kFile);
  EXPECT_EQ(none.intrinsics.distortion, DistortionModel::kNone);
  EXPECT_TRUE(none.intrinsics.coeffs.empty());
}

// Line numbers below are those of the fixture text (rate_hz on 16, resolution 17,
// camera_model 18, intrinsics 19, distortion_model 20, coefficients 21; T_BS keys from 8).

TEST(SensorYaml, RejectsMissingKey) {
  expectCameraError(cameraYamlWith("intrinsics: [458.654, 457.296, 367.215, 248.375] #fu, fv, cu, cv\n", ""), 0,
                    "intrinsics", "missing");
}

TEST(SensorYaml, RejectsScalarWhereListExpected) {
  expectCameraError(cameraYamlWith("[458.654, 457.296, 367.215, 248.375]", "458.654"), 19, "intrinsics",
                    "expected a list of 4 numbers");
}

TEST(SensorYaml, RejectsWrongListSize) {
  expectCameraError(cameraYamlWith("[458.654, 457.296, 367.215, 248.375]", "[458.654, 457.296, 367.215]"), 19,
                    "intrinsics", "expected 4 numbers, found 3");
}

TEST(SensorYaml, RejectsNonNumericListEntry) {
  expectCameraError(cameraYamlWith("457.296", "fv"), 19, "intrinsics", "'fv' is not a number");
}

TEST(SensorYaml, RejectsFractionalResolution) {
  expectCameraError(cameraYamlWith("[752, 480]", "[752.5, 480]"), 17, "resolution", "whole pixel");
}

TEST(SensorYaml, RejectsUnsupportedCameraModel) {
  expectCameraError(cameraYamlWith("camera_model: pinhole", "camera_model: omni"), 18, "camera_model",
                    "not supported");
}

TEST(SensorYaml, RejectsUnknownDistortionModel) {
  expectCameraError(cameraYamlWith("radial-tangential", "fisheye"), 20, "distortion_model", "not supported");
}

TEST(SensorYaml, RejectsWrongCoefficientCount) {
  expectCameraError(cameraYamlWith("1.76187114e-05]", "1.76187114e-05, 0.0]"), 21, "distortion_coefficients",
                    "expected 4 numbers, found 5");
}

TEST(SensorYaml, RejectsNonPositiveRate) {
  expectCameraError(cameraYamlWith("rate_hz: 20", "rate_hz: -20"), 16, "rate_hz", "must be positive");
}

TEST(SensorYaml, RejectsNonFiniteRate) {
  expectCameraError(cameraYamlWith("rate_hz: 20", "rate_hz: .nan"), 16, "rate_hz", "not finite");
}

TEST(SensorYaml, RejectsTransformWithWrongDataSize) {
  expectCameraError(cameraYamlWith("0.0, 0.0, 0.0, 1.0]", "0.0, 0.0, 1.0]"), 10, "T_BS.data",
                    "expected 16 numbers, found 15");
}

TEST(SensorYaml, RejectsTransformWithWrongShape) {
  expectCameraError(cameraYamlWith("rows: 4", "rows: 3"), 8, "T_BS", "expected a 4x4 matrix");
}

TEST(SensorYaml, RejectsTransformWithoutData) {
  const std::string text = "T_BS:\n  cols: 4\n  rows: 4\nrate_hz: 20\n";
  expectCameraError(text, 2, "T_BS.data", "missing");
}

TEST(SensorYaml, RejectsTransformThatIsNotRigid) {
  expectCameraError(cameraYamlWith("0.0148655429818, -0.999880929698", "0.0297310859636, -1.999761859396"), 10,
                    "T_BS.data", "not a rotation");
}

TEST(SensorYaml, RejectsTransformWithBadLastRow) {
  expectCameraError(cameraYamlWith("0.0, 0.0, 0.0, 1.0]", "0.0, 0.0, 0.5, 1.0]"), 10, "T_BS.data",
                    "last row");
}

TEST(SensorYaml, RejectsMalformedYaml) {
  expectCameraError(cameraYamlWith("[752, 480]", "[752, 480"), 18, "", "YAML syntax");
}

TEST(SensorYaml, RejectsTextThatIsNotAMap) {
  expectCameraError("just a sentence\n", 1, "", "expected a map");
}

TEST(SensorYaml, RejectsNonNumericTimeShift) {
  expectCameraError(std::string(test::kCameraSensorYaml) + "timeshift_cam_imu: soon\n", 22, "timeshift_cam_imu",
                    "not a number");
}

TEST(SensorYaml, RejectsMissingImuNoiseKey) {
  expectImuError(imuYamlWith("gyroscope_random_walk:", "gyroscope_random_walkk:"), 0, "gyroscope_random_walk",
                 "missing");
}

TEST(SensorYaml, RejectsNegativeImuNoise) {
  expectImuError(imuYamlWith("2.0000e-3", "-2.0000e-3"), 19, "accelerometer_noise_density", "must not be negative");
}

TEST(SensorYaml, ReportsMissingFile) {
  try {
    readCameraSensorYaml("/nonexistent/sensor.yaml");
    ADD_FAILURE() << "expected ssf::InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/sensor.yaml");
    EXPECT_EQ(e.line(), 0);
  }
}

SE3 randomPose(std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  const Eigen::Quaterniond q(normal(rng), normal(rng), normal(rng), normal(rng));
  return SE3(q, Eigen::Vector3d(normal(rng), normal(rng), normal(rng)));
}

TEST(SensorYaml, CameraRoundTrip) {
  std::mt19937_64 rng(7);
  for (const DistortionModel model :
       {DistortionModel::kRadialTangential, DistortionModel::kEquidistant, DistortionModel::kNone}) {
    CameraCalibration c;
    c.name = "cam1";
    c.rate_hz = 14.999999999999998;
    c.intrinsics.width = 1241;
    c.intrinsics.height = 376;
    c.intrinsics.fx = 718.856;
    c.intrinsics.fy = 718.8560000000001;
    c.intrinsics.cx = 607.1928;
    c.intrinsics.cy = 185.2157;
    c.intrinsics.distortion = model;
    if (model != DistortionModel::kNone) c.intrinsics.coeffs = {-0.1 / 3, 1e-7 / 7, 3.3e-300, -0.0};
    c.T_B_C = randomPose(rng);
    c.time_offset_ns = -1'234'567;

    const CameraCalibration back = parseCameraSensorYaml(cameraSensorYamlText(c), kFile, "cam1");
    EXPECT_EQ(back.name, c.name);
    EXPECT_EQ(back.rate_hz, c.rate_hz);
    EXPECT_EQ(back.intrinsics.width, c.intrinsics.width);
    EXPECT_EQ(back.intrinsics.height, c.intrinsics.height);
    EXPECT_EQ(back.intrinsics.fx, c.intrinsics.fx);
    EXPECT_EQ(back.intrinsics.fy, c.intrinsics.fy);
    EXPECT_EQ(back.intrinsics.cx, c.intrinsics.cx);
    EXPECT_EQ(back.intrinsics.cy, c.intrinsics.cy);
    EXPECT_EQ(back.intrinsics.distortion, c.intrinsics.distortion);
    EXPECT_EQ(back.intrinsics.coeffs, c.intrinsics.coeffs);
    EXPECT_EQ(back.time_offset_ns, c.time_offset_ns);
    EXPECT_EQ(back.T_B_C.translation(), c.T_B_C.translation());
    // Quaternion -> matrix -> quaternion costs a few ulps.
    EXPECT_LT(back.T_B_C.rotation().angularDistance(c.T_B_C.rotation()), 1e-15);
  }
}

TEST(SensorYaml, ImuRoundTripThroughFile) {
  std::mt19937_64 rng(11);
  ImuCalibration c;
  c.noise.rate_hz = 100.0;
  c.noise.gyro_noise_density = 1.0 / 3.0 * 1e-3;
  c.noise.gyro_random_walk = 2e-5 / 7.0;
  c.noise.accel_noise_density = 0.0;
  c.noise.accel_random_walk = 1.0 / 9.0;
  c.T_B_I = randomPose(rng);
  const auto dir = test::makeTempDir("sensor_yaml_imu");
  writeImuSensorYaml(c, dir / "sensor.yaml");
  const ImuCalibration back = readImuSensorYaml(dir / "sensor.yaml");
  EXPECT_EQ(back.noise.rate_hz, c.noise.rate_hz);
  EXPECT_EQ(back.noise.gyro_noise_density, c.noise.gyro_noise_density);
  EXPECT_EQ(back.noise.gyro_random_walk, c.noise.gyro_random_walk);
  EXPECT_EQ(back.noise.accel_noise_density, c.noise.accel_noise_density);
  EXPECT_EQ(back.noise.accel_random_walk, c.noise.accel_random_walk);
  EXPECT_EQ(back.T_B_I.translation(), c.T_B_I.translation());
  EXPECT_LT(back.T_B_I.rotation().angularDistance(c.T_B_I.rotation()), 1e-15);
}

}  // namespace
}  // namespace ssf
