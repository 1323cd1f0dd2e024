// Experiment YAML, top level (see experiment_yaml.h and config/experiments/README.md).
// Sections are read in a fixed order, so the first problem of a file is always the one
// reported.
#include "ssf/experiment/experiment_yaml.h"

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>

#include "ssf/core/input_error.h"
#include "ssf/estimator/initialization_mode.h"
#include "ssf/evaluation/alignment.h"
#include "yaml_sections.h"

namespace ssf::experiment {
namespace {

using namespace yaml_detail;

std::string parseStart(const Context& ctx, const YAML::Node& node, const std::string& key) {
  const std::string start = text(ctx, node, key);
  if (start != kGroundTruthStart && !parseInitializationMode(start)) {
    ctx.fail(node, key, "must be ground-truth, static, dynamic or auto, got '" + start + "'");
  }
  return start;
}

/// `initialization:` one start, or a list of distinct starts (one grid dimension).
std::vector<std::string> parseStarts(const Context& ctx, const YAML::Node& node) {
  if (!node.IsSequence()) return {parseStart(ctx, node, "initialization")};
  if (node.size() == 0) ctx.fail(node, "initialization", "must be a start or a non-empty list of starts");
  std::vector<std::string> starts;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string key = "initialization[" + std::to_string(i) + "]";
    const std::string start = parseStart(ctx, node[i], key);
    if (std::find(starts.begin(), starts.end(), start) != starts.end()) {
      ctx.fail(node[i], key, "duplicate start '" + start + "'");
    }
    starts.push_back(start);
  }
  return starts;
}

void parseHeader(const Context& ctx, const YAML::Node& root, Experiment& x) {
  if (root["name"]) x.name = text(ctx, root["name"], "name");
  if (root["description"]) x.description = text(ctx, root["description"], "description");
  if (root["initialization"]) x.starts = parseStarts(ctx, root["initialization"]);
  if (root["seeds"]) {
    const YAML::Node seeds = root["seeds"];
    if (!seeds.IsSequence() || seeds.size() == 0) ctx.fail(seeds, "seeds", "must be a non-empty list of integers");
    x.seeds.clear();
    for (const YAML::Node& s : seeds) x.seeds.push_back(unsignedInt(ctx, s, "seeds"));
  }
}

/// Returns the dataset names (conditions and sweeps may only name those).
std::set<std::string> parseDatasets(const Context& ctx, const YAML::Node& root, Experiment& x) {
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
  return dataset_names;
}

void parseConditions(const Context& ctx, const YAML::Node& root, double probability,
                     const std::set<std::string>& dataset_names, Experiment& x) {
  const YAML::Node conditions = root["conditions"];
  if (!conditions) {
    x.conditions.push_back(parseCondition(ctx, YAML::Node("normal"), 0, probability));
    return;
  }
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

void parseSweeps(const Context& ctx, const YAML::Node& root, const std::set<std::string>& dataset_names, Experiment& x) {
  const YAML::Node sweeps = root["sweeps"];
  if (!sweeps) return;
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

/// A typo is an error whatever unregistered_estimators says; that policy is for builds that lack a name.
void requireKnownName(const Context& ctx, const YAML::Node& node, std::size_t index, const std::string& name) {
  if (isBuiltInEstimatorName(name)) return;
  std::string list;
  for (const std::string& n : everyBuiltInEstimatorName()) list += (list.empty() ? "" : ", ") + n;
  const YAML::Node at = node.IsMap() && node["name"] ? node["name"] : node;
  ctx.fail(at, "estimators[" + std::to_string(index) + "]", "unknown estimator '" + name + "' (known: " + list + ")");
}

void parseEstimators(const Context& ctx, const YAML::Node& root, const std::vector<std::string>& registered,
                     Experiment& x) {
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
    if (!known) requireKnownName(ctx, estimators[i], i, e.request.name);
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

void parseFailure(const Context& ctx, const YAML::Node& f, Experiment& x) {
  if (!f.IsMap()) ctx.fail(f, "failure", "must be a map");
  checkKeys(ctx, f, "failure", {"min_pose_coverage", "max_ate_over_path", "max_resets_per_minute"});
  if (f["min_pose_coverage"]) x.failure.min_pose_coverage = number(ctx, f["min_pose_coverage"], "failure.min_pose_coverage", 0.0, 1.0);
  if (f["max_ate_over_path"]) x.failure.max_ate_over_path = number(ctx, f["max_ate_over_path"], "failure.max_ate_over_path", 0.0, 1e6);
  if (f["max_resets_per_minute"]) {
    x.failure.max_resets_per_minute = number(ctx, f["max_resets_per_minute"], "failure.max_resets_per_minute", 0.0, 1e6);
  }
}

}  // namespace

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
  parseHeader(ctx, root, x);
  const double probability =
      root["single_kind_probability"] ? number(ctx, root["single_kind_probability"], "single_kind_probability", 0.0, 1.0)
                                      : 0.1;
  const std::set<std::string> dataset_names = parseDatasets(ctx, root, x);
  parseConditions(ctx, root, probability, dataset_names, x);
  parseSweeps(ctx, root, dataset_names, x);
  parseEstimators(ctx, root, registered, x);
  if (root["metrics"]) parseMetrics(ctx, root["metrics"], x);
  if (root["failure"]) parseFailure(ctx, root["failure"], x);
  return x;
}

Experiment loadExperiment(const std::filesystem::path& path, const std::vector<std::string>& registered) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), 0, "", "cannot read the experiment file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parseExperiment(buffer.str(), path.string(), path.parent_path(), registered);
}

}  // namespace ssf::experiment
