// The one place the front-end YAML is parsed and printed.
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "ssf/estimator/input_error.h"
#include "ssf/frontends/tracker_config.h"

namespace ssf {
namespace {

// One KltOptions field bound to an instance; exactly one pointer is set. Parser and
// printer walk the same list, so a key is spelled once.
struct KltField {
  const char* key;
  int* integer = nullptr;
  double* real = nullptr;
  bool* flag = nullptr;
  CornerDetector* detector = nullptr;
  ImageEqualization* equalization = nullptr;
};

std::vector<KltField> kltFields(KltOptions& o) {
  auto i = [](const char* key, int* p) { return KltField{key, p}; };
  auto d = [](const char* key, double* p) { return KltField{key, nullptr, p}; };
  auto b = [](const char* key, bool* p) { return KltField{key, nullptr, nullptr, p}; };
  return {
      i("max_features", &o.max_features),
      i("cell_size_px", &o.cell_size_px),
      d("min_distance_px", &o.min_distance_px),
      i("border_px", &o.border_px),
      KltField{"detector", nullptr, nullptr, nullptr, &o.detector},
      d("gftt_quality", &o.gftt_quality),
      i("gftt_block_size", &o.gftt_block_size),
      i("fast_threshold", &o.fast_threshold),
      i("lk_window_px", &o.lk_window_px),
      i("lk_pyramid_levels", &o.lk_pyramid_levels),
      i("lk_max_iterations", &o.lk_max_iterations),
      d("lk_epsilon_px", &o.lk_epsilon_px),
      d("lk_min_eigenvalue", &o.lk_min_eigenvalue),
      b("anchor_refinement", &o.anchor_refinement),
      i("anchor_max_age_frames", &o.anchor_max_age_frames),
      d("anchor_max_correction_px", &o.anchor_max_correction_px),
      i("anchor_pyramid_levels", &o.anchor_pyramid_levels),
      b("anchor_affine", &o.anchor_affine),
      b("anchor_reanchor_on_failure", &o.anchor_reanchor_on_failure),
      d("anchor_max_deformation", &o.anchor_max_deformation),
      i("anchor_max_iterations", &o.anchor_max_iterations),
      d("anchor_epsilon_px", &o.anchor_epsilon_px),
      b("forward_backward_check", &o.forward_backward_check),
      d("fb_threshold_px", &o.fb_threshold_px),
      b("ransac", &o.ransac),
      d("ransac_threshold_px", &o.ransac_threshold_px),
      d("ransac_confidence", &o.ransac_confidence),
      i("ransac_max_iterations", &o.ransac_max_iterations),
      KltField{"equalization", nullptr, nullptr, nullptr, nullptr, &o.equalization},
      d("clahe_clip_limit", &o.clahe_clip_limit),
      i("clahe_tiles", &o.clahe_tiles),
  };
}

class Parser {
 public:
  explicit Parser(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key, const std::string& problem) const {
    const std::int64_t line = node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
    throw InputError(source_, line, key, problem);
  }

  FeatureTrackerOptions parse(const YAML::Node& root) const {
    FeatureTrackerOptions options;
    if (!root.IsDefined() || root.IsNull()) return options;
    if (!root.IsMap()) fail(root, "", "expected a mapping of front-end settings");
    for (const auto& entry : root) {
      const std::string key = entry.first.as<std::string>();
      if (key == "type") {
        const auto type = entry.second.IsScalar() ? featureTrackerTypeFromString(entry.second.Scalar()) : std::nullopt;
        if (!type) fail(entry.second, key, "expected one of: klt");
        options.type = *type;
      } else if (key == "klt") {
        parseKlt(entry.second, options.klt);
      } else {
        fail(entry.first, key, "unknown key");
      }
    }
    return options;
  }

 private:
  void parseKlt(const YAML::Node& node, KltOptions& klt) const {
    if (node.IsNull()) return;
    if (!node.IsMap()) fail(node, "klt", "expected a mapping");
    std::vector<KltField> fields = kltFields(klt);
    std::vector<YAML::Node> where(fields.size());
    for (const auto& item : node) {
      const std::string key = "klt." + item.first.as<std::string>();
      std::size_t f = 0;
      while (f < fields.size() && "klt." + std::string(fields[f].key) != key) ++f;
      if (f == fields.size()) fail(item.first, key, "unknown key");
      readField(item.second, key, fields[f]);
      where[f] = item.second;
    }
    if (const auto problem = findKltOptionsProblem(klt)) {
      const std::string key = "klt." + problem->field;
      for (std::size_t f = 0; f < fields.size(); ++f) {
        if (fields[f].key == problem->field && where[f].IsDefined()) fail(where[f], key, problem->problem);
      }
      fail(node, key, problem->problem);
    }
  }

  void readField(const YAML::Node& value, const std::string& key, const KltField& field) const {
    if (!value.IsScalar()) fail(value, key, "expected a scalar");
    const std::string& text = value.Scalar();
    try {
      if (field.integer) {
        const long long v = value.as<long long>();
        if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
          fail(value, key, "'" + text + "' is out of the integer range");
        }
        *field.integer = static_cast<int>(v);
      } else if (field.real) {
        *field.real = value.as<double>();
      } else if (field.flag) {
        *field.flag = value.as<bool>();
      } else if (field.detector) {
        const auto d = cornerDetectorFromString(text);
        if (!d) fail(value, key, "'" + text + "' is not one of: gftt, fast");
        *field.detector = *d;
      } else if (field.equalization) {
        const auto e = imageEqualizationFromString(text);
        if (!e) fail(value, key, "'" + text + "' is not one of: none, histogram, clahe");
        *field.equalization = *e;
      }
    } catch (const YAML::BadConversion&) {
      fail(value, key, "'" + text + "' is not " + (field.integer ? "a whole number" : field.real ? "a number" : "true or false"));
    }
  }

  std::string source_;
};

}  // namespace

FeatureTrackerOptions parseFeatureTrackerOptions(const std::string& yaml_text, const std::string& source_name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw InputError(source_name, e.mark.line + 1, "", "YAML syntax: " + e.msg);
  }
  return Parser(source_name).parse(root);
}

FeatureTrackerOptions loadFeatureTrackerOptions(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), 0, "", "cannot open file");
  std::stringstream text;
  text << in.rdbuf();
  return parseFeatureTrackerOptions(text.str(), path.string());
}

std::string toYaml(const FeatureTrackerOptions& options) {
  KltOptions klt = options.klt;  // kltFields binds mutable pointers; printing reads only
  std::ostringstream out;
  out.precision(17);
  out << "type: " << toString(options.type) << "\nklt:\n";
  for (const KltField& field : kltFields(klt)) {
    out << "  " << field.key << ": ";
    if (field.integer) out << *field.integer;
    if (field.real) out << *field.real;
    if (field.flag) out << (*field.flag ? "true" : "false");
    if (field.detector) out << toString(*field.detector);
    if (field.equalization) out << toString(*field.equalization);
    out << "\n";
  }
  return out.str();
}

}  // namespace ssf
