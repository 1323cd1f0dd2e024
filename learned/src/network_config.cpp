#include "ssf/learned/network_config.h"

#include <algorithm>
#include <fstream>
#include <functional>
#include <sstream>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "ssf/estimator/input_error.h"

namespace ssf::learned {

std::string toString(FusionVariant variant) {
  switch (variant) {
    case FusionVariant::kVisionOnly: return "vo";
    case FusionVariant::kDirect: return "direct";
    case FusionVariant::kSoft: return "soft";
    case FusionVariant::kHard: return "hard";
  }
  return "?";
}

std::optional<FusionVariant> fusionVariantFromString(const std::string& name) {
  if (name == "vo") return FusionVariant::kVisionOnly;
  if (name == "direct") return FusionVariant::kDirect;
  if (name == "soft") return FusionVariant::kSoft;
  if (name == "hard") return FusionVariant::kHard;
  return std::nullopt;
}

namespace {

// One table of every key: parsing, range checks and printing read the same list,
// so a field cannot be parsed but not printed (or checked).
struct Field {
  std::string section;
  std::string key;
  double* real = nullptr;
  int* integer = nullptr;
  bool* boolean = nullptr;
  std::string* text = nullptr;
  std::uint64_t* u64 = nullptr;
  double min = 0.0;
  double max = 0.0;
  std::vector<std::string> choices;  ///< allowed values of a text field
};

std::vector<Field> fieldsOf(LearnedConfig& c, std::string* variant_text) {
  NetworkConfig& n = c.network;
  TrainingConfig& t = c.training;
  std::vector<Field> f;
  auto real = [&](const char* s, const char* k, double* v, double lo, double hi) {
    Field x; x.section = s; x.key = k; x.real = v; x.min = lo; x.max = hi; f.push_back(x);
  };
  auto integer = [&](const char* s, const char* k, int* v, double lo, double hi) {
    Field x; x.section = s; x.key = k; x.integer = v; x.min = lo; x.max = hi; f.push_back(x);
  };
  auto boolean = [&](const char* s, const char* k, bool* v) {
    Field x; x.section = s; x.key = k; x.boolean = v; f.push_back(x);
  };
  auto text = [&](const char* s, const char* k, std::string* v, std::vector<std::string> choices) {
    Field x; x.section = s; x.key = k; x.text = v; x.choices = std::move(choices); f.push_back(x);
  };
  text("network", "frame", &n.frame, {"body", "camera"});
  integer("network.visual", "image_width", &n.visual.image_width, 64, 4096);
  integer("network.visual", "image_height", &n.visual.image_height, 64, 4096);
  boolean("network.visual", "color", &n.visual.color);
  real("network.visual", "channel_multiplier", &n.visual.channel_multiplier, 1.0 / 64.0, 4.0);
  integer("network.visual", "feature_size", &n.visual.feature_size, 1, 1 << 16);
  integer("network.inertial", "window_samples", &n.inertial.window_samples, 2, 10000);
  integer("network.inertial", "fc_size", &n.inertial.fc_size, 1, 1 << 16);
  integer("network.inertial", "hidden_size", &n.inertial.hidden_size, 1, 1 << 16);
  integer("network.inertial", "layers", &n.inertial.layers, 1, 16);
  real("network.inertial", "dropout", &n.inertial.dropout, 0.0, 0.99);
  text("network.fusion", "variant", variant_text, {"vo", "direct", "soft", "hard"});
  real("network.fusion", "temperature_start", &n.fusion.temperature_start, 1e-3, 100.0);
  real("network.fusion", "temperature_end", &n.fusion.temperature_end, 1e-3, 100.0);
  integer("network.fusion", "anneal_epochs", &n.fusion.anneal_epochs, 0, 1000000);
  integer("network.regressor", "hidden_size", &n.regressor.hidden_size, 1, 1 << 16);
  integer("network.regressor", "layers", &n.regressor.layers, 1, 16);
  boolean("network.regressor", "bidirectional", &n.regressor.bidirectional);
  real("network.regressor", "dropout", &n.regressor.dropout, 0.0, 0.99);
  text("network.regressor", "streaming", &n.regressor.streaming, {"carry", "window"});
  integer("network.regressor", "window", &n.regressor.window, 1, 100000);
  integer("training", "sequence_length", &t.sequence_length, 1, 100000);
  integer("training", "stride", &t.stride, 1, 100000);
  integer("training", "batch_size", &t.batch_size, 1, 100000);
  integer("training", "epochs", &t.epochs, 0, 1000000);
  integer("training", "patience", &t.patience, 1, 1000000);
  real("training", "learning_rate", &t.learning_rate, 1e-9, 10.0);
  text("training", "lr_schedule", &t.lr_schedule, {"constant", "cosine"});
  real("training", "learning_rate_final", &t.learning_rate_final, 0.0, 10.0);
  real("training", "weight_decay", &t.weight_decay, 0.0, 10.0);
  real("training", "grad_clip", &t.grad_clip, 0.0, 1e6);
  real("training", "kappa", &t.kappa, 0.0, 1e6);
  text("training", "loss_scale", &t.loss_scale, {"global", "sequence", "raw"});
  real("training", "step_scale_floor", &t.step_scale_floor, 0.0, 1.0);
  text("training", "loss", &t.loss, {"mse", "nll"});
  real("training", "nll_weight", &t.nll_weight, 0.0, 1e6);
  { Field x; x.section = "training"; x.key = "seed"; x.u64 = &t.seed; f.push_back(x); }
  text("training", "augmentation", &t.augmentation, {"none", "vision", "all"});
  real("training", "augment_probability", &t.augment_probability, 0.0, 1.0);
  real("training", "mirror_probability", &t.mirror_probability, 0.0, 1.0);
  integer("training", "threads", &t.threads, 1, 1024);
  integer("training", "max_frames_per_sequence", &t.max_frames_per_sequence, 0, 1 << 30);
  integer("training", "max_train_pairs", &t.max_train_pairs, 0, 1 << 30);
  return f;
}

std::string fullKey(const Field& f) { return f.section + "." + f.key; }

void checkField(const Field& f, const std::string& source, std::int64_t line) {
  double value = 0.0;
  if (f.real) value = *f.real;
  else if (f.integer) value = *f.integer;
  else if (f.text) {
    if (!f.choices.empty() && std::find(f.choices.begin(), f.choices.end(), *f.text) == f.choices.end()) {
      std::string list;
      for (const auto& c : f.choices) list += (list.empty() ? "" : "|") + c;
      throw InputError(source, line, fullKey(f), "'" + *f.text + "' is not one of " + list);
    }
    return;
  } else {
    return;
  }
  if (!(value >= f.min && value <= f.max)) {
    std::ostringstream out;
    out << "value " << value << " out of range [" << f.min << ", " << f.max << "]";
    throw InputError(source, line, fullKey(f), out.str());
  }
}

void crossChecks(const LearnedConfig& c, const std::string& source) {
  const VisualEncoderConfig& v = c.network.visual;
  if (v.image_width % 64 != 0 || v.image_height % 64 != 0) {
    throw InputError(source, 0, "network.visual.image_width",
                     "image_width and image_height must be multiples of 64 (FlowNetS downsamples 64x)");
  }
  if (c.network.fusion.temperature_end > c.network.fusion.temperature_start) {
    throw InputError(source, 0, "network.fusion.temperature_end", "must not exceed temperature_start");
  }
  if (c.training.lr_schedule == "cosine" && c.training.learning_rate_final > c.training.learning_rate) {
    throw InputError(source, 0, "training.learning_rate_final", "must not exceed learning_rate (cosine decays)");
  }
}

YAML::Node child(const YAML::Node& node, const std::string& dotted) {
  // yaml-cpp nodes are references: operator= would overwrite the tree, reset() rebinds.
  YAML::Node current;
  current.reset(node);
  std::stringstream parts(dotted);
  std::string part;
  while (std::getline(parts, part, '.')) {
    if (!current.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node next = current[part];
    if (!next.IsDefined()) return next;
    current.reset(next);
  }
  return current;
}

/// Rejects keys no field knows (typos would otherwise silently keep defaults).
void checkUnknownKeys(const YAML::Node& node, const std::string& prefix, const std::vector<Field>& fields,
                      const std::string& source, bool allow_base) {
  if (!node.IsMap()) {
    throw InputError(source, node.Mark().line + 1, prefix.empty() ? "(document)" : prefix, "must be a mapping");
  }
  for (const auto& entry : node) {
    const std::string key = entry.first.as<std::string>();
    const std::string full = prefix.empty() ? key : prefix + "." + key;
    if (full == "base") {
      if (!allow_base) throw InputError(source, entry.first.Mark().line + 1, full, "is read only from a file");
      continue;
    }
    bool is_field = false, is_section = false;
    for (const Field& f : fields) {
      if (fullKey(f) == full) is_field = true;
      if (f.section == full || f.section.rfind(full + ".", 0) == 0) is_section = true;
    }
    if (is_section) {
      checkUnknownKeys(entry.second, full, fields, source, false);
    } else if (!is_field) {
      throw InputError(source, entry.first.Mark().line + 1, full, "unknown key");
    }
  }
}

YAML::Node loadYaml(const std::string& yaml_text, const std::string& source_name) {
  try {
    return YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw InputError(source_name, e.mark.line + 1, "", "YAML syntax error: " + e.msg);
  }
}

LearnedConfig parseOnto(const YAML::Node& root, const std::string& source_name, const LearnedConfig& start,
                        bool allow_base) {
  LearnedConfig config = start;
  std::string variant = toString(config.network.fusion.variant);
  std::vector<Field> fields = fieldsOf(config, &variant);
  if (!root.IsNull()) checkUnknownKeys(root, "", fields, source_name, allow_base);
  for (Field& f : fields) {
    const YAML::Node node = root.IsNull() ? YAML::Node() : child(root, fullKey(f));
    if (!node.IsDefined() || node.IsNull()) continue;
    const std::int64_t line = node.Mark().line + 1;
    try {
      if (f.real) *f.real = node.as<double>();
      if (f.integer) *f.integer = node.as<int>();
      if (f.boolean) *f.boolean = node.as<bool>();
      if (f.text) *f.text = node.as<std::string>();
      if (f.u64) *f.u64 = node.as<std::uint64_t>();
    } catch (const YAML::Exception&) {
      throw InputError(source_name, line, fullKey(f), "wrong type ('" + node.as<std::string>("?") + "')");
    }
    checkField(f, source_name, line);
  }
  config.network.fusion.variant = *fusionVariantFromString(variant);
  crossChecks(config, source_name);
  return config;
}

LearnedConfig loadFile(const std::filesystem::path& path, int depth) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), 0, "", "cannot open network config");
  std::stringstream text;
  text << in.rdbuf();
  const YAML::Node root = loadYaml(text.str(), path.string());
  LearnedConfig start;
  if (root.IsMap() && root["base"].IsDefined()) {
    const YAML::Node base = root["base"];
    const std::int64_t line = base.Mark().line + 1;
    if (!base.IsScalar()) throw InputError(path.string(), line, "base", "must be a file name");
    if (depth >= 8) throw InputError(path.string(), line, "base", "chain deeper than 8 files (a cycle?)");
    start = loadFile(path.parent_path() / base.as<std::string>(), depth + 1);
  }
  return parseOnto(root, path.string(), start, true);
}

}  // namespace

LearnedConfig parseLearnedConfig(const std::string& yaml_text, const std::string& source_name,
                                 const LearnedConfig& start) {
  return parseOnto(loadYaml(yaml_text, source_name), source_name, start, false);
}

LearnedConfig loadLearnedConfig(const std::filesystem::path& path) { return loadFile(path, 0); }


void validateLearnedConfig(const LearnedConfig& config, const std::string& source_name) {
  LearnedConfig copy = config;
  std::string variant = toString(copy.network.fusion.variant);
  for (const Field& f : fieldsOf(copy, &variant)) checkField(f, source_name, 0);
  crossChecks(copy, source_name);
}

std::string toYaml(const LearnedConfig& config) {
  LearnedConfig copy = config;
  std::string variant = toString(copy.network.fusion.variant);
  std::ostringstream out;
  out.precision(10);
  std::string open_section;
  for (const Field& f : fieldsOf(copy, &variant)) {
    // Sections are "a" or "a.b": print each level's header once.
    const auto dot = f.section.find('.');
    const std::string top = f.section.substr(0, dot);
    const std::string sub = dot == std::string::npos ? "" : f.section.substr(dot + 1);
    if (open_section.substr(0, open_section.find('.')) != top) out << top << ":\n";
    if (!sub.empty() && open_section != f.section) out << "  " << sub << ":\n";
    open_section = f.section;
    out << (sub.empty() ? "  " : "    ") << f.key << ": ";
    if (f.real) out << *f.real;
    if (f.integer) out << *f.integer;
    if (f.boolean) out << (*f.boolean ? "true" : "false");
    if (f.text) out << *f.text;
    if (f.u64) out << *f.u64;
    out << "\n";
  }
  return out.str();
}

}  // namespace ssf::learned
