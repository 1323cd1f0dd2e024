// Degradation YAML: presets on disk equal the built-ins, mixes parse, errors name line and key.
#include <gtest/gtest.h>

#include "ssf/degradations/degradation_config.h"
#include "ssf/core/input_error.h"
#include "test_data.h"

namespace ssf {
namespace {

const std::filesystem::path kConfigDir = std::filesystem::path(SSF_SOURCE_DIR) / "config" / "degradations";

TEST(DegradationConfig, PresetFilesEqualBuiltIns) {
  for (const std::string name : {"vision", "all"}) {
    const DegradationConfig from_file = loadDegradationConfig(kConfigDir / (name + ".yaml"));
    EXPECT_EQ(toYaml(from_file), toYaml(degradationPreset(name))) << name;
  }
}

TEST(DegradationConfig, PresetsHaveThePaperRates) {
  const DegradationConfig vision = degradationPreset("vision");
  EXPECT_EQ(vision.occlusion.event.probability, 0.10);
  EXPECT_EQ(vision.blur_noise.event.probability, 0.10);
  EXPECT_EQ(vision.missing_image.event.probability, 0.10);
  EXPECT_EQ(vision.imu_noise_bias.event.probability, 0.0);
  EXPECT_EQ(vision.missing_imu.event.probability, 0.0);
  EXPECT_EQ(vision.spatial_misalignment.event.probability, 0.0);
  EXPECT_EQ(vision.temporal_misalignment.event.probability, 0.0);
  const DegradationConfig all = degradationPreset("all");
  for (const double p : {all.occlusion.event.probability, all.blur_noise.event.probability,
                         all.missing_image.event.probability, all.imu_noise_bias.event.probability,
                         all.missing_imu.event.probability, all.spatial_misalignment.event.probability,
                         all.temporal_misalignment.event.probability}) {
    EXPECT_EQ(p, 0.05);
  }
  EXPECT_EQ(all.occlusion.patch_width, 128);
  EXPECT_EQ(all.blur_noise.sigma_px, 15.0);
  EXPECT_EQ(all.spatial_misalignment.max_angle_deg, 10.0);
  EXPECT_THROW(degradationPreset("fog"), InputError);
}

TEST(DegradationConfig, ParsesAMixOverAPreset) {
  const DegradationConfig c = parseDegradationConfig(
      "preset: vision\n"
      "seed: 18446744073709551615\n"
      "occlusion:\n"
      "  probability: 0.3\n"
      "  duration_frames: 5\n"
      "temporal_misalignment:\n"
      "  probability: 0.125\n"
      "  max_shift_s: 0.1\n",
      "mix.yaml");
  EXPECT_EQ(c.seed, 18446744073709551615ull);
  EXPECT_EQ(c.occlusion.event.probability, 0.3);
  EXPECT_EQ(c.occlusion.event.duration_frames, 5);
  EXPECT_EQ(c.blur_noise.event.probability, 0.10);  // from the preset
  EXPECT_EQ(c.temporal_misalignment.event.probability, 0.125);
  EXPECT_EQ(c.temporal_misalignment.max_shift_s, 0.1);
  EXPECT_EQ(c.temporal_misalignment.min_shift_s, 0.01);  // default kept
  EXPECT_EQ(c.imu_noise_bias.event.probability, 0.0);
}

TEST(DegradationConfig, PrintedYamlReadsBack) {
  DegradationConfig c = degradationPreset("all");
  c.seed = 42;
  c.reference_width = 640;
  c.blur_noise.sigma_px = 1.0 / 3.0;
  c.spatial_misalignment.min_angle_deg = 2.5;
  c.missing_imu.event.duration_frames = 7;
  const DegradationConfig back = parseDegradationConfig(toYaml(c), "printed");
  EXPECT_EQ(toYaml(back), toYaml(c));
  EXPECT_EQ(back.blur_noise.sigma_px, 1.0 / 3.0);
  EXPECT_EQ(back.missing_imu.event.duration_frames, 7);
  EXPECT_EQ(back.seed, 42u);
}

void expectError(const std::string& yaml, std::int64_t line, const std::string& key) {
  try {
    parseDegradationConfig(yaml, "bad.yaml");
    FAIL() << "no error for:\n" << yaml;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "bad.yaml");
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.field(), key) << e.what();
  }
}

TEST(DegradationConfig, ErrorsNameLineAndKey) {
  expectError("occlusion:\n  probability: 0.1\n  patch_sise: 3\n", 3, "occlusion.patch_sise");
  expectError("seed: 1\nfog:\n  probability: 0.1\n", 2, "fog");
  expectError("blur_noise:\n  probability: 1.5\n", 2, "blur_noise.probability");
  expectError("blur_noise:\n  sigma_px: 0\n", 2, "blur_noise.sigma_px");
  expectError("occlusion:\n  patch_width: 12.5\n", 2, "occlusion.patch_width");
  expectError("occlusion:\n  fill_value: 256\n", 2, "occlusion.fill_value");
  expectError("missing_imu:\n  duration_frames: 0\n", 2, "missing_imu.duration_frames");
  expectError("imu_noise_bias:\n  gyro_bias: lots\n", 2, "imu_noise_bias.gyro_bias");
  expectError("spatial_misalignment:\n  min_angle_deg: 20\n", 2, "spatial_misalignment.min_angle_deg");
  expectError("\n\ntemporal_misalignment:\n  min_shift_s: 0.2\n  max_shift_s: 0.1\n", 4,
              "temporal_misalignment.min_shift_s");
  expectError("seed: -3\n", 1, "seed");
  expectError("preset: fog\n", 1, "preset");
  expectError("occlusion: [1, 2]\n", 1, "occlusion");
  expectError("occlusion:\n  probability: [0.1\n", 3, "");
}

TEST(DegradationConfig, MissingFileIsAnInputError) {
  EXPECT_THROW(loadDegradationConfig("/nonexistent/degradations.yaml"), InputError);
}

TEST(DegradationConfig, ValidateCatchesCodeBuiltConfigs) {
  DegradationConfig c;
  c.imu_noise_bias.accel_noise_std = -1.0;
  try {
    validateDegradationConfig(c, "code");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "imu_noise_bias.accel_noise_std");
  }
  EXPECT_NO_THROW(validateDegradationConfig(degradationPreset("all")));
}

}  // namespace
}  // namespace ssf
