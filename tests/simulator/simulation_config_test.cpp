// Profile YAML: the shipped files parse to the built-in values; bad input is an
// InputError naming the file, line and key.
#include <gtest/gtest.h>

#include "ssf/core/input_error.h"
#include "ssf/simulator/simulation_config.h"
#include "test_data.h"

namespace ssf::simulator {
namespace {

TEST(SimulationConfig, ShippedProfilesMatchTheBuiltInValues) {
  for (const char* name : {"car", "mav", "handheld"}) {
    const auto path = std::filesystem::path(SSF_SOURCE_DIR) / "config" / "simulator" / (std::string(name) + ".yaml");
    const SimulationConfig loaded = loadSimulationConfig(path);
    const SimulationConfig builtin = defaultSimulationConfig(*motionProfileFromString(name));
    EXPECT_EQ(loaded.profile, builtin.profile);
    EXPECT_EQ(loaded.duration_s, builtin.duration_s) << name;
    EXPECT_EQ(loaded.start_time_ns, builtin.start_time_ns) << name;
    EXPECT_EQ(loaded.imu.noise.rate_hz, builtin.imu.noise.rate_hz) << name;
    EXPECT_EQ(loaded.camera.rate_hz, builtin.camera.rate_hz) << name;
    EXPECT_EQ(loaded.camera.horizontal_fov_deg, builtin.camera.horizontal_fov_deg) << name;
    EXPECT_EQ(loaded.camera.position_B, builtin.camera.position_B) << name;
    EXPECT_EQ(loaded.render.haze_distance_m, builtin.render.haze_distance_m) << name;
    EXPECT_EQ(loaded.render.ambient, builtin.render.ambient) << name;
    EXPECT_EQ(loaded.car.turn_radius_m, builtin.car.turn_radius_m) << name;
    EXPECT_EQ(loaded.mav.knot_spacing_s, builtin.mav.knot_spacing_s) << name;
    EXPECT_EQ(loaded.handheld.step_length_m, builtin.handheld.step_length_m) << name;
  }
  EXPECT_EQ(defaultSimulationConfig(MotionProfile::kCar).imu.noise.rate_hz, 100.0);
  EXPECT_EQ(defaultSimulationConfig(MotionProfile::kMav).camera.rate_hz, 20.0);
}

TEST(SimulationConfig, OverridesAndDistortion) {
  const SimulationConfig c = parseSimulationConfig(
      "profile: car\nseed: 9\ncamera:\n  width: 320\n  distortion_model: radtan\n"
      "  distortion_coefficients: [-0.2, 0.05, 0.001, 0.0]\n",
      "inline.yaml");
  EXPECT_EQ(c.seed, 9u);
  EXPECT_EQ(c.camera.width, 320);
  EXPECT_EQ(c.camera.distortion, DistortionModel::kRadialTangential);
  ASSERT_EQ(c.camera.distortion_coeffs.size(), 4u);
  EXPECT_EQ(c.camera.distortion_coeffs[0], -0.2);
  EXPECT_EQ(c.camera.rate_hz, 10.0);  // the car default stays
}

void expectError(const std::string& text, int line, const std::string& field) {
  try {
    parseSimulationConfig(text, "bad.yaml");
    FAIL() << "no error for:\n" << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "bad.yaml");
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.field(), field) << e.what();
  }
}

TEST(SimulationConfig, BadInputNamesFileLineAndKey) {
  expectError("profile: boat\n", 1, "profile");
  expectError("profile: mav\nduration_s: -3\n", 2, "duration_s");
  expectError("profile: mav\ncamera:\n  width: 64\n  hieght: 32\n", 4, "camera.hieght");
  expectError("profile: mav\nimu:\n  rate_hz: fast\n", 3, "imu.rate_hz");
  expectError("profile: car\ncar:\n  speed_min_mps: 10\n  speed_max_mps: 8\n", 4, "car.speed_max_mps");
  expectError("profile: mav\ncamera:\n  distortion_model: radtan\n  distortion_coefficients: [0.1]\n", 4,
              "camera.distortion_coefficients");
  expectError("profile: mav\nrender: [1, 2]\n", 2, "render");
}

}  // namespace
}  // namespace ssf::simulator
