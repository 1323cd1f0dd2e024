#include "ssf/frontends/klt_options.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace ssf {
namespace {

bool finite(double x) { return std::isfinite(x); }

// Collects the first failed check: "<value>: expected <range>".
class Checker {
 public:
  template <typename T>
  void require(bool ok, const char* field, T value, const char* expected) {
    if (ok || problem_) return;
    std::ostringstream text;
    text << value << ": expected " << expected;
    problem_ = config::FieldProblem{field, text.str()};
  }
  std::optional<config::FieldProblem> problem() const { return problem_; }

 private:
  std::optional<config::FieldProblem> problem_;
};

}  // namespace

std::optional<config::FieldProblem> findKltOptionsProblem(const KltOptions& o) {
  Checker c;
  c.require(o.max_features >= 1, "max_features", o.max_features, ">= 1");
  c.require(o.cell_size_px >= 4, "cell_size_px", o.cell_size_px, ">= 4");
  c.require(finite(o.min_distance_px) && o.min_distance_px >= 0.0, "min_distance_px", o.min_distance_px, ">= 0");
  c.require(o.border_px >= 0, "border_px", o.border_px, ">= 0");
  c.require(o.gftt_quality > 0.0 && o.gftt_quality <= 1.0, "gftt_quality", o.gftt_quality, "in (0, 1]");
  c.require(o.gftt_block_size >= 3 && o.gftt_block_size % 2 == 1, "gftt_block_size", o.gftt_block_size, "odd, >= 3");
  c.require(o.fast_threshold >= 1 && o.fast_threshold <= 254, "fast_threshold", o.fast_threshold, "in [1, 254]");
  c.require(o.lk_window_px >= 5 && o.lk_window_px % 2 == 1, "lk_window_px", o.lk_window_px, "odd, >= 5");
  c.require(o.lk_pyramid_levels >= 0 && o.lk_pyramid_levels <= 8, "lk_pyramid_levels", o.lk_pyramid_levels,
            "in [0, 8]");
  c.require(o.lk_max_iterations >= 1, "lk_max_iterations", o.lk_max_iterations, ">= 1");
  c.require(finite(o.lk_epsilon_px) && o.lk_epsilon_px > 0.0, "lk_epsilon_px", o.lk_epsilon_px, "> 0");
  c.require(finite(o.lk_min_eigenvalue) && o.lk_min_eigenvalue >= 0.0, "lk_min_eigenvalue", o.lk_min_eigenvalue,
            ">= 0");
  c.require(o.anchor_max_age_frames >= 1, "anchor_max_age_frames", o.anchor_max_age_frames, ">= 1");
  c.require(finite(o.anchor_max_correction_px) && o.anchor_max_correction_px > 0.0, "anchor_max_correction_px",
            o.anchor_max_correction_px, "> 0");
  c.require(o.anchor_pyramid_levels >= 0 && o.anchor_pyramid_levels <= 8, "anchor_pyramid_levels",
            o.anchor_pyramid_levels, "in [0, 8]");
  c.require(finite(o.anchor_max_deformation) && o.anchor_max_deformation > 0.0, "anchor_max_deformation",
            o.anchor_max_deformation, "> 0");
  c.require(o.anchor_max_iterations >= 1, "anchor_max_iterations", o.anchor_max_iterations, ">= 1");
  c.require(finite(o.anchor_epsilon_px) && o.anchor_epsilon_px > 0.0, "anchor_epsilon_px", o.anchor_epsilon_px, "> 0");
  c.require(finite(o.fb_threshold_px) && o.fb_threshold_px > 0.0, "fb_threshold_px", o.fb_threshold_px, "> 0");
  c.require(finite(o.ransac_threshold_px) && o.ransac_threshold_px > 0.0, "ransac_threshold_px",
            o.ransac_threshold_px, "> 0");
  c.require(o.ransac_confidence > 0.0 && o.ransac_confidence < 1.0, "ransac_confidence", o.ransac_confidence,
            "in (0, 1)");
  c.require(o.ransac_max_iterations >= 1, "ransac_max_iterations", o.ransac_max_iterations, ">= 1");
  c.require(finite(o.clahe_clip_limit) && o.clahe_clip_limit > 0.0, "clahe_clip_limit", o.clahe_clip_limit, "> 0");
  c.require(o.clahe_tiles >= 1, "clahe_tiles", o.clahe_tiles, ">= 1");
  return c.problem();
}

void validateKltOptions(const KltOptions& options) {
  if (const auto problem = findKltOptionsProblem(options)) {
    throw std::invalid_argument("KltOptions." + problem->key + " = " + problem->problem);
  }
}

std::optional<CornerDetector> cornerDetectorFromString(const std::string& name) {
  if (name == "gftt") return CornerDetector::kGftt;
  if (name == "fast") return CornerDetector::kFast;
  return std::nullopt;
}

std::string toString(CornerDetector detector) {
  switch (detector) {
    case CornerDetector::kGftt: return "gftt";
    case CornerDetector::kFast: return "fast";
  }
  return "unknown";
}

std::optional<ImageEqualization> imageEqualizationFromString(const std::string& name) {
  if (name == "none") return ImageEqualization::kNone;
  if (name == "histogram") return ImageEqualization::kHistogram;
  if (name == "clahe") return ImageEqualization::kClahe;
  return std::nullopt;
}

std::string toString(ImageEqualization equalization) {
  switch (equalization) {
    case ImageEqualization::kNone: return "none";
    case ImageEqualization::kHistogram: return "histogram";
    case ImageEqualization::kClahe: return "clahe";
  }
  return "unknown";
}

}  // namespace ssf
