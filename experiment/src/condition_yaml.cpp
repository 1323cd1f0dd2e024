// `conditions:` and `sweeps:` of the experiment YAML, and the degradation of a
// condition name (experiment_yaml.h).
#include <cstdio>
#include <filesystem>
#include <string>

#include "ssf/degradations/labels.h"
#include "ssf/core/input_error.h"
#include "ssf/experiment/experiment_yaml.h"
#include "yaml_sections.h"

namespace ssf::experiment {
namespace yaml_detail {
namespace {

/// The degradation of a map condition: its config file, or its kind / preset / name.
void parseConditionSource(const Context& ctx, const YAML::Node& node, const std::string& where, double p,
                          ConditionSpec& c) {
  if (node["config"]) {
    const std::filesystem::path file = ctx.resolve(text(ctx, node["config"], where + ".config"));
    if (!std::filesystem::exists(file)) ctx.fail(node["config"], where + ".config", "file does not exist: " + file.string());
    c.degradation = loadDegradationConfig(file);
    c.description = "degradations of " + file.filename().string();
    return;
  }
  const YAML::Node from = node["kind"] ? node["kind"] : node["preset"] ? node["preset"] : node["name"];
  const std::string key = node["kind"] ? ".kind" : node["preset"] ? ".preset" : ".name";
  try {
    c.degradation = conditionDegradation(text(ctx, from, where + key), p, ctx.source);
  } catch (const InputError& e) {
    ctx.fail(from, where + key, e.problem());
  }
}

std::string defaultDescription(const ConditionSpec& c) {
  if (!c.degradation) return "clean sensors";
  if (c.name == "vision") return "occlusion, blur+noise, missing images at 10 % each";
  if (c.name == "all") return "all seven degradations at 5 % each";
  return "one degradation kind";
}

/// `preset` with every kind it uses at event rate `rate` (the other kinds stay off).
DegradationConfig scaledPreset(const std::string& preset, double rate) {
  DegradationConfig config = degradationPreset(preset);
  for (DegradationEventOptions* event :
       {&config.occlusion.event, &config.blur_noise.event, &config.missing_image.event, &config.imu_noise_bias.event,
        &config.missing_imu.event, &config.spatial_misalignment.event, &config.temporal_misalignment.event}) {
    if (event->probability > 0.0) event->probability = rate;
  }
  return config;
}

std::string rateText(double rate) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g", rate);
  return text;
}

/// A sweep's rates: a non-empty, increasing list in [0, 1].
std::vector<double> sweepRates(const Context& ctx, const YAML::Node& node, const std::string& where) {
  const YAML::Node rates_node = node["rates"];
  if (!rates_node || !rates_node.IsSequence() || rates_node.size() == 0) {
    ctx.fail(rates_node ? rates_node : node, where + ".rates", "must be a non-empty list of rates in [0, 1]");
  }
  std::vector<double> rates;
  for (const YAML::Node& r : rates_node) {
    rates.push_back(number(ctx, r, where + ".rates", 0.0, 1.0));
    if (rates.size() > 1 && !(rates.back() > rates[rates.size() - 2])) ctx.fail(r, where + ".rates", "must increase");
  }
  return rates;
}

}  // namespace

ConditionSpec parseCondition(const Context& ctx, const YAML::Node& node, std::size_t index, double probability) {
  const std::string where = "conditions[" + std::to_string(index) + "]";
  ConditionSpec c;
  if (node.IsScalar()) {
    c.name = text(ctx, node, where);
    try {
      c.degradation = conditionDegradation(c.name, probability, ctx.source);
    } catch (const InputError& e) {
      ctx.fail(node, where, e.problem());
    }
  } else if (node.IsMap()) {
    checkKeys(ctx, node, where, {"name", "kind", "preset", "config", "probability", "datasets", "profiles"});
    if (!node["name"]) ctx.fail(node, where + ".name", "is required");
    c.name = text(ctx, node["name"], where + ".name");
    const double p = node["probability"] ? number(ctx, node["probability"], where + ".probability", 0.0, 1.0) : probability;
    const int sources = (node["kind"] ? 1 : 0) + (node["preset"] ? 1 : 0) + (node["config"] ? 1 : 0);
    if (sources > 1) ctx.fail(node, where, "give at most one of kind, preset, config");
    parseConditionSource(ctx, node, where, p, c);
    if (node["datasets"]) c.datasets = stringList(ctx, node["datasets"], where + ".datasets");
    if (node["profiles"]) c.profiles = stringList(ctx, node["profiles"], where + ".profiles");
  } else {
    ctx.fail(node, where, "must be a condition name or a map");
  }
  if (c.description.empty()) c.description = defaultDescription(c);
  return c;
}

std::vector<ConditionSpec> parseSweep(const Context& ctx, const YAML::Node& node, std::size_t index) {
  const std::string where = "sweeps[" + std::to_string(index) + "]";
  if (!node.IsMap()) ctx.fail(node, where, "must be a map with name, kind or preset, rates");
  checkKeys(ctx, node, where, {"name", "kind", "preset", "rates", "datasets", "profiles"});
  if (!node["name"]) ctx.fail(node, where + ".name", "is required");
  const std::string name = text(ctx, node["name"], where + ".name");
  if (name.empty() || name.find('@') != std::string::npos) ctx.fail(node["name"], where + ".name", "must be non-empty without '@'");
  if ((node["kind"] ? 1 : 0) + (node["preset"] ? 1 : 0) != 1) ctx.fail(node, where, "give exactly one of kind, preset");
  const bool is_kind = static_cast<bool>(node["kind"]);
  const std::string key = is_kind ? ".kind" : ".preset";
  const std::string source = text(ctx, node[is_kind ? "kind" : "preset"], where + key);
  if (is_kind && !degradationKindFromString(source)) ctx.fail(node["kind"], where + ".kind", "unknown degradation kind '" + source + "'");
  if (!is_kind && source != "vision" && source != "all") ctx.fail(node["preset"], where + ".preset", "must be vision or all");
  std::vector<ConditionSpec> points;
  for (double rate : sweepRates(ctx, node, where)) {
    ConditionSpec c;
    c.name = name + "@" + rateText(rate);
    c.sweep = name;
    c.intensity = rate;
    c.intensity_label = is_kind ? "event rate of " + source : "event rate of each kind of the " + source + " preset";
    if (rate > 0.0) {
      c.degradation = is_kind ? conditionDegradation(source, rate, ctx.source) : scaledPreset(source, rate);
    }
    c.description = rate > 0.0 ? source + " at event rate " + rateText(rate) + " (sweep " + name + ")"
                               : "clean sensors (sweep " + name + ", rate 0)";
    if (node["datasets"]) c.datasets = stringList(ctx, node["datasets"], where + ".datasets");
    if (node["profiles"]) c.profiles = stringList(ctx, node["profiles"], where + ".profiles");
    points.push_back(std::move(c));
  }
  return points;
}

}  // namespace yaml_detail

std::optional<DegradationConfig> conditionDegradation(const std::string& name, double probability,
                                                      const std::string& source_name) {
  if (name == "normal" || name == "none" || name == "clean") return std::nullopt;
  if (name == "vision" || name == "all") return degradationPreset(name);
  const std::optional<DegradationKind> kind = degradationKindFromString(name);
  if (!kind) {
    std::string known;
    for (DegradationKind k : allDegradationKinds()) known += ", " + toString(k);
    throw InputError(source_name, 0, "condition", "unknown condition '" + name + "' (normal, vision, all" + known + ")");
  }
  DegradationConfig config;  // every probability 0: only the chosen kind happens
  DegradationEventOptions* event = nullptr;
  switch (*kind) {
    case DegradationKind::kOcclusion: event = &config.occlusion.event; break;
    case DegradationKind::kBlurNoise: event = &config.blur_noise.event; break;
    case DegradationKind::kMissingImage: event = &config.missing_image.event; break;
    case DegradationKind::kImuNoiseBias: event = &config.imu_noise_bias.event; break;
    case DegradationKind::kMissingImu: event = &config.missing_imu.event; break;
    case DegradationKind::kSpatialMisalignment: event = &config.spatial_misalignment.event; break;
    case DegradationKind::kTemporalMisalignment: event = &config.temporal_misalignment.event; break;
  }
  event->probability = probability;
  validateDegradationConfig(config, source_name);
  return config;
}

}  // namespace ssf::experiment
