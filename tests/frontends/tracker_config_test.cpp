// The front-end YAML: the shipped file, round trips, and errors naming line and key.
#include <gtest/gtest.h>

#include <string>

#include "ssf/core/input_error.h"
#include "ssf/frontends/tracker_config.h"

namespace ssf {
namespace {

void expectSame(const KltOptions& a, const KltOptions& b) {
  // toYaml prints every field, so equal text means equal options.
  FeatureTrackerOptions x, y;
  x.klt = a;
  y.klt = b;
  EXPECT_EQ(toYaml(x), toYaml(y));
}

TEST(TrackerConfig, ShippedFileHoldsTheBuiltInDefaults) {
  const FeatureTrackerOptions options = loadFeatureTrackerOptions(std::string(SSF_SOURCE_DIR) + "/config/frontends/klt.yaml");
  EXPECT_EQ(options.type, FeatureTrackerType::kKlt);
  expectSame(options.klt, KltOptions{});
}

TEST(TrackerConfig, RoundTripsEveryField) {
  FeatureTrackerOptions options;
  KltOptions& k = options.klt;
  k.max_features = 123;
  k.cell_size_px = 17;
  k.min_distance_px = 7.25;
  k.border_px = 9;
  k.detector = CornerDetector::kGftt;
  k.gftt_quality = 0.05;
  k.gftt_block_size = 5;
  k.fast_threshold = 33;
  k.lk_window_px = 19;
  k.lk_pyramid_levels = 2;
  k.lk_max_iterations = 11;
  k.lk_epsilon_px = 0.003;
  k.lk_min_eigenvalue = 2e-4;
  k.forward_backward_check = false;
  k.fb_threshold_px = 0.8;
  k.ransac = false;
  k.ransac_threshold_px = 1.7;
  k.ransac_confidence = 0.95;
  k.ransac_max_iterations = 77;
  k.equalization = ImageEqualization::kClahe;
  k.clahe_clip_limit = 3.5;
  k.clahe_tiles = 4;
  k.anchor_refinement = false;
  k.anchor_max_age_frames = 7;
  k.anchor_max_correction_px = 0.6;
  k.anchor_pyramid_levels = 2;
  k.anchor_affine = false;
  k.anchor_reanchor_on_failure = true;
  k.anchor_max_deformation = 0.3;
  k.anchor_max_iterations = 12;
  k.anchor_epsilon_px = 0.02;
  const std::string text = toYaml(options);
  const FeatureTrackerOptions back = parseFeatureTrackerOptions(text, "round_trip");
  EXPECT_EQ(toYaml(back), text);
  EXPECT_EQ(back.klt.max_features, 123);
  EXPECT_EQ(back.klt.detector, CornerDetector::kGftt);
  EXPECT_EQ(back.klt.equalization, ImageEqualization::kClahe);
  EXPECT_FALSE(back.klt.ransac);
  EXPECT_DOUBLE_EQ(back.klt.lk_epsilon_px, 0.003);
  EXPECT_FALSE(back.klt.anchor_refinement);
  EXPECT_EQ(back.klt.anchor_max_age_frames, 7);
  EXPECT_DOUBLE_EQ(back.klt.anchor_max_correction_px, 0.6);
  EXPECT_TRUE(back.klt.anchor_reanchor_on_failure);
  EXPECT_DOUBLE_EQ(back.klt.anchor_max_deformation, 0.3);
  EXPECT_EQ(back.klt.anchor_max_iterations, 12);
  EXPECT_DOUBLE_EQ(back.klt.anchor_epsilon_px, 0.02);
}

TEST(TrackerConfig, AbsentFieldsKeepDefaults) {
  const FeatureTrackerOptions options = parseFeatureTrackerOptions("klt:\n  max_features: 90\n", "partial");
  KltOptions expected;
  expected.max_features = 90;
  expectSame(options.klt, expected);
  expectSame(parseFeatureTrackerOptions("", "empty").klt, KltOptions{});
}

void expectError(const std::string& yaml, std::int64_t line, const std::string& field) {
  try {
    parseFeatureTrackerOptions(yaml, "bad.yaml");
    ADD_FAILURE() << "no error for:\n" << yaml;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "bad.yaml");
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.field(), field) << e.what();
  }
}

TEST(TrackerConfig, ErrorsNameLineAndKey) {
  expectError("type: orb\n", 1, "type");
  expectError("colour: red\n", 1, "colour");
  expectError("klt:\n  max_features: 10\n  speed: 3\n", 3, "klt.speed");
  expectError("klt:\n  max_features: ten\n", 2, "klt.max_features");
  expectError("klt:\n  max_features: 2.5\n", 2, "klt.max_features");
  expectError("klt:\n  cell_size_px: 16\n  max_features: 0\n", 3, "klt.max_features");  // range
  expectError("klt:\n  lk_window_px: 14\n", 2, "klt.lk_window_px");                      // odd only
  expectError("klt:\n  fb_threshold_px: .nan\n", 2, "klt.fb_threshold_px");
  expectError("klt:\n  ransac: maybe\n", 2, "klt.ransac");
  expectError("klt:\n  detector: orb\n", 2, "klt.detector");
  expectError("klt:\n  equalization: [a]\n", 2, "klt.equalization");
  expectError("klt: 3\n", 1, "klt");
  expectError("klt:\n  max_features: [1\n", 3, "");  // YAML syntax, at the end where yaml-cpp notices
}

TEST(TrackerConfig, MissingFileIsAnInputError) {
  EXPECT_THROW(loadFeatureTrackerOptions("/nonexistent/klt.yaml"), InputError);
}

}  // namespace
}  // namespace ssf
