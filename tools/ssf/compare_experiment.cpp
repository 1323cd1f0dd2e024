// Experiment YAML (see compare_experiment.h and config/experiments/README.md).
#include "compare_experiment.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "ssf/degradations/labels.h"
#include "ssf/estimator/input_error.h"
#include "ssf/estimator/initialization_mode.h"
#include "ssf/evaluation/alignment.h"

namespace ssf::cli {
namespace {

/// Parsing context: the file name for errors and the folder relative paths start from.
struct Context {
  std::string source;
  std::filesystem::path base_dir;

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key, const std::string& problem) const {
    const std::int64_t line = node.IsDefined() && node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
    throw InputError(source, line, key, problem);
  }

  std::filesystem::path resolve(const std::string& path) const {
    const std::filesystem::path p(path);
    return p.is_absolute() || base_dir.empty() ? p : base_dir / p;
  }
};

template <typename T>
T scalar(const Context& ctx, const YAML::Node& node, const std::string& key, const char* type_name) {
  if (!node.IsScalar()) ctx.fail(node, key, std::string("must be ") + type_name);
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    ctx.fail(node, key, std::string("must be ") + type_name + ", got '" + node.Scalar() + "'");
  }
}

std::string text(const Context& ctx, const YAML::Node& node, const std::string& key) {
  return scalar<std::string>(ctx, node, key, "a string");
}

bool boolean(const Context& ctx, const YAML::Node& node, const std::string& key) {
  return scalar<bool>(ctx, node, key, "true or false");
}

double number(const Context& ctx, const YAML::Node& node, const std::string& key, double min, double max) {
  const double value = scalar<double>(ctx, node, key, "a number");
  if (!(value >= min && value <= max)) {
    char range[96];
    std::snprintf(range, sizeof(range), "must be in [%g, %g], got %g", min, max, value);
    ctx.fail(node, key, range);
  }
  return value;
}

std::uint64_t unsignedInt(const Context& ctx, const YAML::Node& node, const std::string& key) {
  if (node.IsScalar() && !node.Scalar().empty() && node.Scalar()[0] == '-') {
    ctx.fail(node, key, "must be a non-negative integer, got '" + node.Scalar() + "'");
  }
  return scalar<std::uint64_t>(ctx, node, key, "a non-negative integer");
}

std::vector<std::string> stringList(const Context& ctx, const YAML::Node& node, const std::string& key) {
  if (!node.IsSequence()) ctx.fail(node, key, "must be a list of strings");
  std::vector<std::string> out;
  for (const YAML::Node& item : node) out.push_back(text(ctx, item, key));
  return out;
}

std::vector<double> numberList(const Context& ctx, const YAML::Node& node, const std::string& key, double min) {
  if (!node.IsSequence() || node.size() == 0) ctx.fail(node, key, "must be a non-empty list of numbers");
  std::vector<double> out;
  for (const YAML::Node& item : node) out.push_back(number(ctx, item, key, min, 1e9));
  return out;
}

/// Rejects keys not in `known` (typos must not be silently ignored).
void checkKeys(const Context& ctx, const YAML::Node& map, const std::string& where, const std::set<std::string>& known) {
  for (const auto& entry : map) {
    const std::string key = entry.first.as<std::string>();
    if (!known.count(key)) {
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
      ctx.fail(entry.first, where.empty() ? key : where + "." + key, "unknown key (known: " + list + ")");
    }
  }
}

void parseResolution(const Context& ctx, const YAML::Node& node, const std::string& key, DatasetSpec& d) {
  const std::string value = text(ctx, node, key);
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(value.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') || w < 16 ||
      h < 16 || w > 8192 || h > 8192) {
    ctx.fail(node, key, "must be WxH with 16..8192 pixels each, got '" + value + "'");
  }
  d.width = w;
  d.height = h;
}

/// A dataset input that is absent fails at its line before anything is written;
/// an optional dataset is skipped later, with a note in the report.
void requirePresent(const Context& ctx, const YAML::Node& node, const std::string& key,
                    const std::filesystem::path& path, bool optional) {
  if (optional || std::filesystem::exists(path)) return;
  ctx.fail(node, key, "does not exist: " + path.string() + " (add optional: true to skip the dataset when absent)");
}

DatasetSpec parseDataset(const Context& ctx, const YAML::Node& node, std::size_t index) {
  const std::string where = "datasets[" + std::to_string(index) + "]";
  if (!node.IsMap()) ctx.fail(node, where, "must be a map with name, kind, ...");
  checkKeys(ctx, node, where,
            {"name", "kind", "profile", "seed", "duration_s", "resolution", "simulator_config", "path", "optional",
             "trajectory", "times", "max_frames"});
  DatasetSpec d;
  if (!node["name"]) ctx.fail(node, where + ".name", "is required");
  d.name = text(ctx, node["name"], where + ".name");
  if (d.name.empty() || d.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") !=
                            std::string::npos) {
    ctx.fail(node["name"], where + ".name", "must be letters, digits, '_' or '-', got '" + d.name + "'");
  }
  const std::string kind = node["kind"] ? text(ctx, node["kind"], where + ".kind") : "simulated";
  if (kind == "simulated") {
    d.kind = DatasetSpec::Kind::kSimulated;
    if (!node["profile"]) ctx.fail(node, where + ".profile", "is required for a simulated dataset");
    d.profile = text(ctx, node["profile"], where + ".profile");
    if (d.profile != "car" && d.profile != "mav" && d.profile != "handheld") {
      ctx.fail(node["profile"], where + ".profile", "must be car, mav or handheld, got '" + d.profile + "'");
    }
    if (node["seed"]) d.seed = unsignedInt(ctx, node["seed"], where + ".seed");
    if (node["duration_s"]) d.duration_s = number(ctx, node["duration_s"], where + ".duration_s", 0.5, 3600.0);
    if (node["resolution"]) parseResolution(ctx, node["resolution"], where + ".resolution", d);
    if (node["simulator_config"]) {
      d.simulator_config = ctx.resolve(text(ctx, node["simulator_config"], where + ".simulator_config"));
      if (!std::filesystem::exists(d.simulator_config)) {
        ctx.fail(node["simulator_config"], where + ".simulator_config",
                 "file does not exist: " + d.simulator_config.string());
      }
    }
    if (node["path"]) ctx.fail(node["path"], where + ".path", "is for kind: folder");
  } else if (kind == "folder") {
    d.kind = DatasetSpec::Kind::kFolder;
    if (!node["path"]) ctx.fail(node, where + ".path", "is required for a folder dataset");
    d.path = ctx.resolve(text(ctx, node["path"], where + ".path"));
    d.profile = node["profile"] ? text(ctx, node["profile"], where + ".profile") : d.name;
    if (node["optional"]) d.optional = boolean(ctx, node["optional"], where + ".optional");
    for (const char* key : {"seed", "duration_s", "resolution", "simulator_config"}) {
      if (node[key]) ctx.fail(node[key], where + "." + key, "is for kind: simulated");
    }
    requirePresent(ctx, node["path"], where + ".path", d.path, d.optional);
  } else if (kind == "real_motion") {
    d.kind = DatasetSpec::Kind::kRealMotion;
    if (!node["trajectory"]) ctx.fail(node, where + ".trajectory", "is required for a real_motion dataset");
    d.trajectory = ctx.resolve(text(ctx, node["trajectory"], where + ".trajectory"));
    if (node["times"]) d.times = ctx.resolve(text(ctx, node["times"], where + ".times"));
    d.profile = node["profile"] ? text(ctx, node["profile"], where + ".profile") : d.name;
    if (node["seed"]) d.seed = unsignedInt(ctx, node["seed"], where + ".seed");
    if (node["resolution"]) {
      parseResolution(ctx, node["resolution"], where + ".resolution", d);
      d.resolution_given = true;
    }
    if (node["max_frames"]) d.max_frames = static_cast<std::size_t>(number(ctx, node["max_frames"], where + ".max_frames", 0, 1e7));
    if (node["optional"]) d.optional = boolean(ctx, node["optional"], where + ".optional");
    for (const char* key : {"duration_s", "simulator_config", "path"}) {
      if (node[key]) ctx.fail(node[key], where + "." + key, "is not for kind: real_motion");
    }
    requirePresent(ctx, node["trajectory"], where + ".trajectory", d.trajectory, d.optional);
    if (node["times"]) requirePresent(ctx, node["times"], where + ".times", d.times, d.optional);
  } else {
    ctx.fail(node["kind"], where + ".kind", "must be simulated, real_motion or folder, got '" + kind + "'");
  }
  return d;
}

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
    if (node["config"]) {
      const std::filesystem::path file = ctx.resolve(text(ctx, node["config"], where + ".config"));
      if (!std::filesystem::exists(file)) ctx.fail(node["config"], where + ".config", "file does not exist: " + file.string());
      c.degradation = loadDegradationConfig(file);
      c.description = "degradations of " + file.filename().string();
    } else {
      const YAML::Node from = node["kind"] ? node["kind"] : node["preset"] ? node["preset"] : node["name"];
      const std::string key = node["kind"] ? ".kind" : node["preset"] ? ".preset" : ".name";
      try {
        c.degradation = conditionDegradation(text(ctx, from, where + key), p, ctx.source);
      } catch (const InputError& e) {
        ctx.fail(from, where + key, e.problem());
      }
    }
    if (node["datasets"]) c.datasets = stringList(ctx, node["datasets"], where + ".datasets");
    if (node["profiles"]) c.profiles = stringList(ctx, node["profiles"], where + ".profiles");
  } else {
    ctx.fail(node, where, "must be a condition name or a map");
  }
  if (c.description.empty()) {
    if (!c.degradation) {
      c.description = "clean sensors";
    } else if (c.name == "vision") {
      c.description = "occlusion, blur+noise, missing images at 10 % each";
    } else if (c.name == "all") {
      c.description = "all seven degradations at 5 % each";
    } else {
      c.description = "one degradation kind";
    }
  }
  return c;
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

/// One `sweeps:` entry -> one condition per rate, named "<name>@<rate>"; rate 0 is clean.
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
  const YAML::Node rates_node = node["rates"];
  if (!rates_node || !rates_node.IsSequence() || rates_node.size() == 0) {
    ctx.fail(rates_node ? rates_node : node, where + ".rates", "must be a non-empty list of rates in [0, 1]");
  }
  std::vector<double> rates;
  for (const YAML::Node& r : rates_node) {
    rates.push_back(number(ctx, r, where + ".rates", 0.0, 1.0));
    if (rates.size() > 1 && !(rates.back() > rates[rates.size() - 2])) ctx.fail(r, where + ".rates", "must increase");
  }
  std::vector<ConditionSpec> points;
  for (double rate : rates) {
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

EstimatorSpec parseEstimator(const Context& ctx, const YAML::Node& node, std::size_t index) {
  const std::string where = "estimators[" + std::to_string(index) + "]";
  EstimatorSpec e;
  if (node.IsScalar()) {
    e.request.name = text(ctx, node, where);
  } else if (node.IsMap()) {
    checkKeys(ctx, node, where, {"name", "label", "model", "estimator_config", "frontend_config"});
    if (!node["name"]) ctx.fail(node, where + ".name", "is required");
    e.request.name = text(ctx, node["name"], where + ".name");
    if (node["label"]) e.label = text(ctx, node["label"], where + ".label");
    auto file = [&](const char* key, std::string& out) {
      if (!node[key]) return;
      const std::filesystem::path p = ctx.resolve(text(ctx, node[key], where + "." + key));
      if (!std::filesystem::exists(p)) ctx.fail(node[key], where + "." + key, "file does not exist: " + p.string());
      out = p.string();
    };
    file("model", e.request.model);
    file("estimator_config", e.request.estimator_config);
    file("frontend_config", e.request.frontend_config);
  } else {
    ctx.fail(node, where, "must be an estimator name or a map");
  }
  if (e.label.empty()) e.label = e.request.name;
  return e;
}

void parseMetrics(const Context& ctx, const YAML::Node& node, Experiment& x) {
  if (!node.IsMap()) ctx.fail(node, "metrics", "must be a map");
  checkKeys(ctx, node, "metrics", {"alignment", "kitti_lengths", "kitti_step_frames", "rpe_deltas"});
  if (node["alignment"]) {
    x.alignment_name = text(ctx, node["alignment"], "metrics.alignment");
    const auto method = evaluation::alignmentMethodFromString(x.alignment_name);
    if (!method) ctx.fail(node["alignment"], "metrics.alignment", "must be none, se3, sim3 or posyaw");
    x.evaluation.alignment = *method;
  }
  if (node["kitti_lengths"]) x.evaluation.kitti.segment_lengths_m = numberList(ctx, node["kitti_lengths"], "metrics.kitti_lengths", 1e-3);
  if (node["kitti_step_frames"]) {
    x.evaluation.kitti.step_frames = static_cast<std::size_t>(number(ctx, node["kitti_step_frames"], "metrics.kitti_step_frames", 1, 1e6));
  }
  if (node["rpe_deltas"]) x.evaluation.rpe.deltas_m = numberList(ctx, node["rpe_deltas"], "metrics.rpe_deltas", 1e-3);
}

}  // namespace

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

Experiment parseExperiment(const std::string& yaml_text, const std::string& source_name,
                           const std::filesystem::path& base_dir, const std::vector<std::string>& registered) {
  const Context ctx{source_name, base_dir};
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw InputError(source_name, e.mark.line + 1, "", "YAML syntax: " + e.msg);
  }
  if (!root.IsMap()) throw InputError(source_name, 0, "", "an experiment must be a YAML map");
  checkKeys(ctx, root, "",
            {"name", "description", "initialization", "seeds", "single_kind_probability", "datasets", "conditions",
             "sweeps", "estimators", "unregistered_estimators", "metrics", "failure"});
  Experiment x;
  x.source = source_name;
  if (root["name"]) x.name = text(ctx, root["name"], "name");
  if (root["description"]) x.description = text(ctx, root["description"], "description");
  if (root["initialization"]) {
    const std::string init = text(ctx, root["initialization"], "initialization");
    if (init != "ground-truth" && !parseInitializationMode(init)) {
      ctx.fail(root["initialization"], "initialization", "must be ground-truth, static, dynamic or auto");
    }
    x.initialize_from_ground_truth = init == "ground-truth";
    if (!x.initialize_from_ground_truth) x.initialization = init;
  }
  if (root["seeds"]) {
    const YAML::Node seeds = root["seeds"];
    if (!seeds.IsSequence() || seeds.size() == 0) ctx.fail(seeds, "seeds", "must be a non-empty list of integers");
    x.seeds.clear();
    for (const YAML::Node& s : seeds) x.seeds.push_back(unsignedInt(ctx, s, "seeds"));
  }
  const double probability =
      root["single_kind_probability"] ? number(ctx, root["single_kind_probability"], "single_kind_probability", 0.0, 1.0)
                                      : 0.1;

  const YAML::Node datasets = root["datasets"];
  if (!datasets || !datasets.IsSequence() || datasets.size() == 0) {
    ctx.fail(datasets ? datasets : root, "datasets", "must be a non-empty list");
  }
  std::set<std::string> dataset_names;
  for (std::size_t i = 0; i < datasets.size(); ++i) {
    DatasetSpec d = parseDataset(ctx, datasets[i], i);
    if (!dataset_names.insert(d.name).second) ctx.fail(datasets[i]["name"], "datasets[" + std::to_string(i) + "].name", "duplicate name '" + d.name + "'");
    x.datasets.push_back(std::move(d));
  }

  const YAML::Node conditions = root["conditions"];
  if (!conditions) {
    x.conditions.push_back(parseCondition(ctx, YAML::Node("normal"), 0, probability));
  } else {
    if (!conditions.IsSequence() || conditions.size() == 0) ctx.fail(conditions, "conditions", "must be a non-empty list");
    std::set<std::string> names;
    for (std::size_t i = 0; i < conditions.size(); ++i) {
      ConditionSpec c = parseCondition(ctx, conditions[i], i, probability);
      if (!names.insert(c.name).second) ctx.fail(conditions[i], "conditions[" + std::to_string(i) + "]", "duplicate condition '" + c.name + "'");
      for (const std::string& d : c.datasets) {
        if (!dataset_names.count(d)) ctx.fail(conditions[i], "conditions[" + std::to_string(i) + "].datasets", "unknown dataset '" + d + "'");
      }
      x.conditions.push_back(std::move(c));
    }
  }
  if (const YAML::Node sweeps = root["sweeps"]) {
    if (!sweeps.IsSequence()) ctx.fail(sweeps, "sweeps", "must be a list");
    std::set<std::string> sweep_names;
    for (std::size_t i = 0; i < sweeps.size(); ++i) {
      const std::string where = "sweeps[" + std::to_string(i) + "]";
      std::vector<ConditionSpec> points = parseSweep(ctx, sweeps[i], i);
      if (!sweep_names.insert(points.front().sweep).second) {
        ctx.fail(sweeps[i], where + ".name", "duplicate sweep '" + points.front().sweep + "'");
      }
      for (ConditionSpec& c : points) {
        if (std::any_of(x.conditions.begin(), x.conditions.end(), [&c](const ConditionSpec& o) { return o.name == c.name; })) {
          ctx.fail(sweeps[i], where + ".name", "condition '" + c.name + "' exists already");
        }
        for (const std::string& d : c.datasets) {
          if (!dataset_names.count(d)) ctx.fail(sweeps[i], where + ".datasets", "unknown dataset '" + d + "'");
        }
        x.conditions.push_back(std::move(c));
      }
    }
  }

  std::string unregistered = "skip";
  if (root["unregistered_estimators"]) {
    unregistered = text(ctx, root["unregistered_estimators"], "unregistered_estimators");
    if (unregistered != "skip" && unregistered != "fail") {
      ctx.fail(root["unregistered_estimators"], "unregistered_estimators", "must be skip or fail");
    }
  }
  const YAML::Node estimators = root["estimators"];
  if (!estimators || !estimators.IsSequence() || estimators.size() == 0) {
    ctx.fail(estimators ? estimators : root, "estimators", "must be a non-empty list");
  }
  std::set<std::string> labels;
  for (std::size_t i = 0; i < estimators.size(); ++i) {
    EstimatorSpec e = parseEstimator(ctx, estimators[i], i);
    if (!labels.insert(e.label).second) ctx.fail(estimators[i], "estimators[" + std::to_string(i) + "]", "duplicate estimator '" + e.label + "'");
    const bool known = std::find(registered.begin(), registered.end(), e.request.name) != registered.end();
    // A typo is an error whatever unregistered_estimators says; that policy is for builds that lack a name.
    if (!known && !isBuiltInEstimatorName(e.request.name)) {
      std::string list;
      for (const std::string& n : everyBuiltInEstimatorName()) list += (list.empty() ? "" : ", ") + n;
      const YAML::Node at = estimators[i].IsMap() && estimators[i]["name"] ? estimators[i]["name"] : estimators[i];
      ctx.fail(at, "estimators[" + std::to_string(i) + "]", "unknown estimator '" + e.request.name + "' (known: " + list + ")");
    }
    if (!known && unregistered == "skip") {
      x.skipped_estimators.push_back({e.label, "not registered in this build of ssf"});
      continue;
    }
    if (!known) {  // `fail`: kept as a row whose runs fail with this reason
      e.unavailable = "not built: '" + e.request.name + "' is not registered in this build of ssf";
    }
    x.estimators.push_back(std::move(e));
  }
  if (std::none_of(x.estimators.begin(), x.estimators.end(), [](const EstimatorSpec& e) { return e.unavailable.empty(); })) {
    ctx.fail(estimators, "estimators", "none of the listed estimators is registered in this build");
  }

  if (root["metrics"]) parseMetrics(ctx, root["metrics"], x);
  if (root["failure"]) {
    const YAML::Node f = root["failure"];
    if (!f.IsMap()) ctx.fail(f, "failure", "must be a map");
    checkKeys(ctx, f, "failure", {"min_pose_coverage", "max_ate_over_path", "max_resets_per_minute"});
    if (f["min_pose_coverage"]) x.failure.min_pose_coverage = number(ctx, f["min_pose_coverage"], "failure.min_pose_coverage", 0.0, 1.0);
    if (f["max_ate_over_path"]) x.failure.max_ate_over_path = number(ctx, f["max_ate_over_path"], "failure.max_ate_over_path", 0.0, 1e6);
    if (f["max_resets_per_minute"]) {
      x.failure.max_resets_per_minute = number(ctx, f["max_resets_per_minute"], "failure.max_resets_per_minute", 0.0, 1e6);
    }
  }
  return x;
}

std::string resetFailure(std::size_t resets, double span_s, const FailureCriteria& failure) {
  const double allowed = failure.max_resets_per_minute * std::max(1.0, span_s / 60.0);
  if (static_cast<double>(resets) <= allowed) return "";
  char text[160];
  std::snprintf(text, sizeof(text), "re-initialized %zu times in %.1f s (more than %g per minute)", resets, span_s,
                failure.max_resets_per_minute);
  return text;
}

Experiment loadExperiment(const std::filesystem::path& path, const std::vector<std::string>& registered) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), 0, "", "cannot read the experiment file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parseExperiment(buffer.str(), path.string(), path.parent_path(), registered);
}

}  // namespace ssf::cli
