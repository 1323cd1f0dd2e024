// The one place the degradation YAML is parsed (config/degradations/README.md).
#include "config_fields.h"
#include "ssf/core/config_reader.h"
#include "ssf/core/input_error.h"
#include "ssf/degradations/degradation_config.h"

namespace ssf {
namespace {

void declare(config::Schema& schema, const std::string& key, const detail::ConfigField& field) {
  if (field.integer) {
    schema.integer(key, field.integer, static_cast<int>(field.min), static_cast<int>(field.max), field.unit);
  } else {
    schema.real(key, field.real, field.min, field.max, field.unit);
  }
}

// The schema over detail::topLevelFields / kindSections, the one list of fields.
config::Schema schema(DegradationConfig& config) {
  config::Schema s;
  s.skip("preset").unsignedInteger("seed", &config.seed);
  for (const auto& field : detail::topLevelFields(config)) declare(s, field.key, field);
  for (const auto& section : detail::kindSections(config)) {
    const std::string name = toString(section.kind);
    for (const auto& field : section.fields) declare(s, name + "." + field.key, field);
    s.check([&config, kind = section.kind, name]() -> std::optional<config::FieldProblem> {
      std::string key;
      const std::string problem = detail::crossFieldProblem(config, kind, &key);
      if (problem.empty()) return std::nullopt;
      return config::FieldProblem{name + "." + key, problem};
    });
  }
  return s;
}

DegradationConfig parse(const YAML::Node& root, const std::string& source) {
  // A preset, when named, is the base the other keys override.
  DegradationConfig config;
  const YAML::Node preset = root.IsMap() ? root["preset"] : YAML::Node();
  if (preset.IsDefined()) {
    const config::Location at{source, "preset"};
    try {
      config = degradationPreset(config::readText(preset, at));
    } catch (const InputError& e) {
      if (e.file() == source) throw;
      at.fail(preset, e.problem());
    }
  }
  schema(config).read(root, source);
  return config;
}

}  // namespace

DegradationConfig parseDegradationConfig(const std::string& yaml_text, const std::string& source_name) {
  return parse(config::loadText(yaml_text, source_name), source_name);
}

DegradationConfig loadDegradationConfig(const std::filesystem::path& path) {
  return parse(config::loadFile(path), path.string());
}

}  // namespace ssf
