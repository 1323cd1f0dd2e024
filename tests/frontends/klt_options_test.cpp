// KltOptions range checks and enum names.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "ssf/frontends/klt_options.h"

namespace ssf {
namespace {

TEST(KltOptions, DefaultsAreValid) { EXPECT_NO_THROW(validateKltOptions(KltOptions{})); }

TEST(KltOptions, EachOutOfRangeFieldIsNamed) {
  struct Case {
    std::string field;
    std::function<void(KltOptions&)> spoil;
  };
  const std::vector<Case> cases = {
      {"max_features", [](KltOptions& o) { o.max_features = 0; }},
      {"cell_size_px", [](KltOptions& o) { o.cell_size_px = 3; }},
      {"min_distance_px", [](KltOptions& o) { o.min_distance_px = -1.0; }},
      {"border_px", [](KltOptions& o) { o.border_px = -1; }},
      {"gftt_quality", [](KltOptions& o) { o.gftt_quality = 0.0; }},
      {"gftt_block_size", [](KltOptions& o) { o.gftt_block_size = 4; }},
      {"fast_threshold", [](KltOptions& o) { o.fast_threshold = 255; }},
      {"lk_window_px", [](KltOptions& o) { o.lk_window_px = 20; }},
      {"lk_pyramid_levels", [](KltOptions& o) { o.lk_pyramid_levels = 9; }},
      {"lk_max_iterations", [](KltOptions& o) { o.lk_max_iterations = 0; }},
      {"lk_epsilon_px", [](KltOptions& o) { o.lk_epsilon_px = 0.0; }},
      {"lk_min_eigenvalue", [](KltOptions& o) { o.lk_min_eigenvalue = -1e-4; }},
      {"anchor_max_age_frames", [](KltOptions& o) { o.anchor_max_age_frames = 0; }},
      {"anchor_max_correction_px", [](KltOptions& o) { o.anchor_max_correction_px = 0.0; }},
      {"anchor_pyramid_levels", [](KltOptions& o) { o.anchor_pyramid_levels = 9; }},
      {"anchor_max_deformation", [](KltOptions& o) { o.anchor_max_deformation = -1.0; }},
      {"anchor_max_iterations", [](KltOptions& o) { o.anchor_max_iterations = 0; }},
      {"anchor_epsilon_px", [](KltOptions& o) { o.anchor_epsilon_px = 0.0; }},
      {"fb_threshold_px", [](KltOptions& o) { o.fb_threshold_px = std::nan(""); }},
      {"ransac_threshold_px", [](KltOptions& o) { o.ransac_threshold_px = 0.0; }},
      {"ransac_confidence", [](KltOptions& o) { o.ransac_confidence = 1.0; }},
      {"ransac_max_iterations", [](KltOptions& o) { o.ransac_max_iterations = 0; }},
      {"clahe_clip_limit", [](KltOptions& o) { o.clahe_clip_limit = 0.0; }},
      {"clahe_tiles", [](KltOptions& o) { o.clahe_tiles = 0; }},
  };
  for (const Case& c : cases) {
    KltOptions options;
    c.spoil(options);
    try {
      validateKltOptions(options);
      ADD_FAILURE() << c.field << ": no error";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("KltOptions." + c.field + " ="), std::string::npos) << e.what();
    }
  }
}

TEST(KltOptions, EnumNamesRoundTrip) {
  for (const CornerDetector d : {CornerDetector::kGftt, CornerDetector::kFast}) {
    EXPECT_EQ(cornerDetectorFromString(toString(d)), d);
  }
  for (const ImageEqualization e : {ImageEqualization::kNone, ImageEqualization::kHistogram, ImageEqualization::kClahe}) {
    EXPECT_EQ(imageEqualizationFromString(toString(e)), e);
  }
  EXPECT_FALSE(cornerDetectorFromString("orb").has_value());
  EXPECT_FALSE(imageEqualizationFromString("gamma").has_value());
}

}  // namespace
}  // namespace ssf
