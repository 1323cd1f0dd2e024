// The one place the front-end YAML is parsed and printed.
#include <limits>

#include "ssf/core/config_reader.h"
#include "ssf/frontends/tracker_config.h"

namespace ssf {
namespace {

// The ranges live in findKltOptionsProblem (the library checks options built in code
// the same way); the schema adds the types, the words and the units.
constexpr int kAnyInt = std::numeric_limits<int>::max();
constexpr double kAnyReal = std::numeric_limits<double>::max();

config::Schema schema(FeatureTrackerOptions& options) {
  KltOptions& o = options.klt;
  config::Schema s;
  auto i = [&s](const char* key, int* value, const char* unit = "") {
    s.integer(std::string("klt.") + key, value, -kAnyInt, kAnyInt, unit);
  };
  auto d = [&s](const char* key, double* value, const char* unit = "") {
    s.real(std::string("klt.") + key, value, -kAnyReal, kAnyReal, unit);
  };
  auto b = [&s](const char* key, bool* value) { s.flag(std::string("klt.") + key, value); };
  s.choice("type", &options.type, {FeatureTrackerType::kKlt});
  i("max_features", &o.max_features);
  i("cell_size_px", &o.cell_size_px, "px");
  d("min_distance_px", &o.min_distance_px, "px");
  i("border_px", &o.border_px, "px");
  s.choice("klt.detector", &o.detector, {CornerDetector::kGftt, CornerDetector::kFast});
  d("gftt_quality", &o.gftt_quality);
  i("gftt_block_size", &o.gftt_block_size, "px");
  i("fast_threshold", &o.fast_threshold, "grey levels");
  i("lk_window_px", &o.lk_window_px, "px");
  i("lk_pyramid_levels", &o.lk_pyramid_levels);
  i("lk_max_iterations", &o.lk_max_iterations);
  d("lk_epsilon_px", &o.lk_epsilon_px, "px");
  d("lk_min_eigenvalue", &o.lk_min_eigenvalue);
  b("anchor_refinement", &o.anchor_refinement);
  i("anchor_max_age_frames", &o.anchor_max_age_frames, "frames");
  d("anchor_max_correction_px", &o.anchor_max_correction_px, "px");
  i("anchor_pyramid_levels", &o.anchor_pyramid_levels);
  b("anchor_affine", &o.anchor_affine);
  b("anchor_reanchor_on_failure", &o.anchor_reanchor_on_failure);
  d("anchor_max_deformation", &o.anchor_max_deformation);
  i("anchor_max_iterations", &o.anchor_max_iterations);
  d("anchor_epsilon_px", &o.anchor_epsilon_px, "px");
  b("forward_backward_check", &o.forward_backward_check);
  d("fb_threshold_px", &o.fb_threshold_px, "px");
  b("ransac", &o.ransac);
  d("ransac_threshold_px", &o.ransac_threshold_px, "px");
  d("ransac_confidence", &o.ransac_confidence);
  i("ransac_max_iterations", &o.ransac_max_iterations);
  s.choice("klt.equalization", &o.equalization,
           {ImageEqualization::kNone, ImageEqualization::kHistogram, ImageEqualization::kClahe});
  d("clahe_clip_limit", &o.clahe_clip_limit);
  i("clahe_tiles", &o.clahe_tiles);
  s.check([&o]() -> std::optional<config::FieldProblem> {
    std::optional<config::FieldProblem> problem = findKltOptionsProblem(o);
    if (problem) problem->key = "klt." + problem->key;
    return problem;
  });
  return s;
}

}  // namespace

FeatureTrackerOptions parseFeatureTrackerOptions(const std::string& yaml_text, const std::string& source_name) {
  FeatureTrackerOptions options;
  schema(options).read(config::loadText(yaml_text, source_name), source_name);
  return options;
}

FeatureTrackerOptions loadFeatureTrackerOptions(const std::filesystem::path& path) {
  FeatureTrackerOptions options;
  schema(options).read(config::loadFile(path), path.string());
  return options;
}

std::string toYaml(const FeatureTrackerOptions& options) {
  FeatureTrackerOptions copy = options;  // the schema binds mutable pointers; printing reads only
  return schema(copy).print();
}

}  // namespace ssf
