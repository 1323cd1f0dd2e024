// The one place the degradation YAML is parsed (config/degradations/README.md).
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "config_fields.h"
#include "ssf/degradations/degradation_config.h"
#include "ssf/estimator/input_error.h"

namespace ssf {
namespace {

class Parser {
 public:
  explicit Parser(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key, const std::string& problem) const {
    const std::int64_t line = node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
    throw InputError(source_, line, key, problem);
  }

  void readField(const YAML::Node& node, const std::string& key, const detail::ConfigField& field) const {
    if (!node.IsScalar()) fail(node, key, "expected a number");
    double value = 0.0;
    try {
      value = node.as<double>();
    } catch (const YAML::BadConversion&) {
      fail(node, key, "'" + node.Scalar() + "' is not a number");
    }
    if (!std::isfinite(value)) fail(node, key, "'" + node.Scalar() + "' is not finite");
    if (field.integer && value != std::floor(value)) fail(node, key, "expected a whole number");
    if (!(value >= field.min && value <= field.max)) {
      std::ostringstream problem;
      problem << "value " << node.Scalar() << " out of range [" << field.min << ", " << field.max << "]";
      fail(node, key, problem.str());
    }
    if (field.integer) {
      *field.integer = static_cast<int>(value);
    } else {
      *field.real = value;
    }
  }

  DegradationConfig parse(const YAML::Node& root) const {
    if (!root.IsDefined() || root.IsNull()) return DegradationConfig{};
    if (!root.IsMap()) fail(root, "", "expected a mapping of degradation settings");

    // A preset, when named, is the base the other keys override.
    DegradationConfig config;
    if (const YAML::Node preset = root["preset"]) {
      if (!preset.IsScalar()) fail(preset, "preset", "expected a preset name");
      try {
        config = degradationPreset(preset.Scalar());
      } catch (const InputError& e) {
        fail(preset, "preset", e.problem());
      }
    }

    auto top = detail::topLevelFields(config);
    auto sections = detail::kindSections(config);
    for (const auto& entry : root) {
      const std::string key = entry.first.as<std::string>();
      const YAML::Node& value = entry.second;
      if (key == "preset") continue;
      if (key == "seed") {
        try {
          config.seed = value.as<std::uint64_t>();
        } catch (const YAML::BadConversion&) {
          fail(value, key, "expected a non-negative whole number");
        }
        continue;
      }
      if (const auto* field = findField(top, key)) {
        readField(value, key, *field);
        continue;
      }
      const auto section = std::find_if(sections.begin(), sections.end(),
                                        [&](const detail::ConfigSection& s) { return toString(s.kind) == key; });
      if (section == sections.end()) fail(entry.first, key, "unknown key");
      if (value.IsNull()) continue;
      if (!value.IsMap()) fail(value, key, "expected a mapping");
      for (const auto& item : value) {
        const std::string field_key = item.first.as<std::string>();
        const std::string full_key = key + "." + field_key;
        const auto* field = findField(section->fields, field_key);
        if (!field) fail(item.first, full_key, "unknown key");
        readField(item.second, full_key, *field);
      }
      std::string bad_key;
      const std::string problem = detail::crossFieldProblem(config, section->kind, &bad_key);
      if (!problem.empty()) fail(value, key + "." + bad_key, problem);
    }
    return config;
  }

 private:
  static const detail::ConfigField* findField(const std::vector<detail::ConfigField>& fields, const std::string& key) {
    for (const auto& field : fields) {
      if (field.key == key) return &field;
    }
    return nullptr;
  }

  std::string source_;
};

}  // namespace

DegradationConfig parseDegradationConfig(const std::string& yaml_text, const std::string& source_name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw InputError(source_name, e.mark.line + 1, "", "YAML syntax: " + e.msg);
  }
  return Parser(source_name).parse(root);
}

DegradationConfig loadDegradationConfig(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), 0, "", "cannot open file");
  std::stringstream text;
  text << in.rdbuf();
  return parseDegradationConfig(text.str(), path.string());
}

}  // namespace ssf
