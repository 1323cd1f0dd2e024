// The MSCKF's YAML section (msckf_config.h): values reach the options, the calibration
// fills the sensor values, errors name file, line and key, and what it prints reads back.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "ssf/core/input_error.h"
#include "ssf/estimator/msckf_config.h"

namespace ssf {
namespace {

std::string writeYaml(const std::string& name, const std::string& text) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() / ("ssf_msckf_config_" + name + ".yaml");
  std::ofstream(path) << text;
  return path.string();
}

std::string errorOf(const std::string& yaml_text) {
  MsckfEstimatorOptions options;
  try {
    applyMsckfConfig(writeYaml("bad", yaml_text), options);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(MsckfConfig, CalibrationFillsTheSensorValues) {
  RigCalibration rig;
  rig.camera.intrinsics.fx = 400.0;
  rig.camera.intrinsics.fy = 410.0;
  rig.camera.time_offset_ns = -2'500'000;
  rig.camera.T_B_C = SE3(Eigen::Quaterniond(0.5, 0.5, 0.5, 0.5), Eigen::Vector3d(0.1, -0.2, 0.3));
  rig.imu.noise.gyro_noise_density = 3e-4;
  const MsckfEstimatorOptions options = msckfOptionsFor(rig);
  EXPECT_DOUBLE_EQ(options.filter.focal_length_px, 405.0);
  EXPECT_EQ(options.filter.time_offset_ns, -2'500'000);
  EXPECT_EQ(options.filter.T_B_C.translation(), rig.camera.T_B_C.translation());
  EXPECT_DOUBLE_EQ(options.filter.imu_noise.gyro_noise_density, 3e-4);
}

TEST(MsckfConfig, AppliesNestedKeysAndKeepsTheRest) {
  MsckfEstimatorOptions options;
  const MsckfEstimatorOptions defaults;
  applyMsckfConfig(writeYaml("good", "sliding_window: {window_size: 3}  # another estimator's section\n"
                                     "msckf:\n  max_clones: 15\n  triangulation: {max_depth_m: 40.5}\n"
                                     "  zero_velocity: {enabled: false}\n  static_init: {window_s: 0.5}\n"),
                   options);
  EXPECT_EQ(options.filter.max_clones, 15);
  EXPECT_DOUBLE_EQ(options.filter.triangulation.max_depth_m, 40.5);
  EXPECT_FALSE(options.filter.zero_velocity.enabled);   // on by default
  EXPECT_DOUBLE_EQ(options.static_init.window_s, 0.5);
  EXPECT_DOUBLE_EQ(options.filter.pixel_noise_px, defaults.filter.pixel_noise_px);
  EXPECT_EQ(options.filter.min_track_length, defaults.filter.min_track_length);
}

TEST(MsckfConfig, ErrorsNameFileLineAndKey) {
  std::string e = errorOf("msckf:\n  max_clones: 12\n  max_clone: 3\n");
  EXPECT_NE(e.find("ssf_msckf_config_bad.yaml:3"), std::string::npos) << e;
  EXPECT_NE(e.find("msckf.max_clone"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;
  e = errorOf("msckf:\n  triangulation:\n    max_depth_m: far\n");
  EXPECT_NE(e.find(":3"), std::string::npos) << e;
  EXPECT_NE(e.find("msckf.triangulation.max_depth_m"), std::string::npos) << e;
  EXPECT_NE(e.find("'far' is not a number"), std::string::npos) << e;
  e = errorOf("msckf:\n  pixel_noise_px: -1\n");
  EXPECT_NE(e.find("-1 is outside [1e-06, 1000] px"), std::string::npos) << e;
  e = errorOf("msckf:\n  chi2_gating: maybe\n");
  EXPECT_NE(e.find("'maybe' is not true or false"), std::string::npos) << e;
  e = errorOf("msckf: [1, 2]\n");
  EXPECT_NE(e.find("expected a mapping"), std::string::npos) << e;
}

TEST(MsckfConfig, PrintedSettingsReadBackToTheSameOptions) {
  MsckfEstimatorOptions changed;
  changed.filter.max_clones = 17;
  changed.filter.chi2_gating = false;
  changed.filter.consistency.window_s = 2.25;
  changed.static_init.max_gyro_std = 0.05;
  const std::string printed = msckfConfigYaml(changed);
  MsckfEstimatorOptions read;
  applyMsckfConfig(writeYaml("round_trip", printed), read);
  EXPECT_EQ(msckfConfigYaml(read), printed);
  EXPECT_EQ(read.filter.max_clones, 17);
  EXPECT_FALSE(read.filter.chi2_gating);
}

}  // namespace
}  // namespace ssf
