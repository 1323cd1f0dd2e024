#include "ssf/learned/network_config.h"

#include "ssf/core/config_reader.h"
#include "ssf/core/input_error.h"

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

// Every key of a network config, declared once: parsing, range checks and printing.
// `variant` is the fusion variant's word, bound while the schema lives.
config::Schema schema(LearnedConfig& c, std::string* variant, bool allow_base) {
  NetworkConfig& n = c.network;
  TrainingConfig& t = c.training;
  config::Schema s;
  if (allow_base) {
    s.skip("base");
  } else {
    s.custom("base", [](const YAML::Node& node, const config::Location& at) { at.fail(node, "is read only from a file"); },
             nullptr);
  }
  s.word("network.frame", &n.frame, {"body", "camera"})
      .integer("network.visual.image_width", &n.visual.image_width, 64, 4096, "px, a multiple of 64")
      .integer("network.visual.image_height", &n.visual.image_height, 64, 4096, "px, a multiple of 64")
      .flag("network.visual.color", &n.visual.color)
      .real("network.visual.channel_multiplier", &n.visual.channel_multiplier, 1.0 / 64.0, 4.0)
      .integer("network.visual.feature_size", &n.visual.feature_size, 1, 1 << 16)
      .integer("network.inertial.window_samples", &n.inertial.window_samples, 2, 10000, "IMU samples")
      .integer("network.inertial.fc_size", &n.inertial.fc_size, 1, 1 << 16)
      .integer("network.inertial.hidden_size", &n.inertial.hidden_size, 1, 1 << 16)
      .integer("network.inertial.layers", &n.inertial.layers, 1, 16)
      .real("network.inertial.dropout", &n.inertial.dropout, 0.0, 0.99)
      .word("network.fusion.variant", variant, {"vo", "direct", "soft", "hard"})
      .real("network.fusion.temperature_start", &n.fusion.temperature_start, 1e-3, 100.0)
      .real("network.fusion.temperature_end", &n.fusion.temperature_end, 1e-3, 100.0)
      .integer("network.fusion.anneal_epochs", &n.fusion.anneal_epochs, 0, 1000000, "epochs")
      .integer("network.regressor.hidden_size", &n.regressor.hidden_size, 1, 1 << 16)
      .integer("network.regressor.layers", &n.regressor.layers, 1, 16)
      .flag("network.regressor.bidirectional", &n.regressor.bidirectional)
      .real("network.regressor.dropout", &n.regressor.dropout, 0.0, 0.99)
      .word("network.regressor.streaming", &n.regressor.streaming, {"carry", "window"})
      .integer("network.regressor.window", &n.regressor.window, 1, 100000, "frames");
  s.integer("training.sequence_length", &t.sequence_length, 1, 100000, "frame pairs")
      .integer("training.stride", &t.stride, 1, 100000, "frames")
      .integer("training.batch_size", &t.batch_size, 1, 100000, "sequences")
      .integer("training.epochs", &t.epochs, 0, 1000000)
      .integer("training.patience", &t.patience, 1, 1000000, "epochs")
      .real("training.learning_rate", &t.learning_rate, 1e-9, 10.0)
      .word("training.lr_schedule", &t.lr_schedule, {"constant", "cosine"})
      .real("training.learning_rate_final", &t.learning_rate_final, 0.0, 10.0)
      .real("training.weight_decay", &t.weight_decay, 0.0, 10.0)
      .real("training.grad_clip", &t.grad_clip, 0.0, 1e6)
      .real("training.kappa", &t.kappa, 0.0, 1e6)
      .word("training.loss_scale", &t.loss_scale, {"global", "sequence", "raw"})
      .real("training.step_scale_floor", &t.step_scale_floor, 0.0, 1.0)
      .word("training.loss", &t.loss, {"mse", "nll"})
      .real("training.nll_weight", &t.nll_weight, 0.0, 1e6)
      .unsignedInteger("training.seed", &t.seed)
      .word("training.augmentation", &t.augmentation, {"none", "vision", "all"})
      .real("training.augment_probability", &t.augment_probability, 0.0, 1.0)
      .real("training.mirror_probability", &t.mirror_probability, 0.0, 1.0)
      .integer("training.threads", &t.threads, 1, 1024)
      .integer("training.max_frames_per_sequence", &t.max_frames_per_sequence, 0, 1 << 30, "0 = all")
      .integer("training.max_train_pairs", &t.max_train_pairs, 0, 1 << 30, "0 = all");
  s.check([&n]() -> std::optional<config::FieldProblem> {
    if (n.visual.image_width % 64 != 0 || n.visual.image_height % 64 != 0) {
      return config::FieldProblem{"network.visual.image_width",
                                  "image_width and image_height must be multiples of 64 (FlowNetS downsamples 64x)"};
    }
    if (n.fusion.temperature_end > n.fusion.temperature_start) {
      return config::FieldProblem{"network.fusion.temperature_end", "must not exceed temperature_start"};
    }
    return std::nullopt;
  });
  s.check([&t]() -> std::optional<config::FieldProblem> {
    if (t.lr_schedule == "cosine" && t.learning_rate_final > t.learning_rate) {
      return config::FieldProblem{"training.learning_rate_final", "must not exceed learning_rate (cosine decays)"};
    }
    return std::nullopt;
  });
  return s;
}

LearnedConfig parseOnto(const YAML::Node& root, const std::string& source_name, const LearnedConfig& start,
                        bool allow_base) {
  LearnedConfig config = start;
  std::string variant = toString(config.network.fusion.variant);
  schema(config, &variant, allow_base).read(root, source_name);
  config.network.fusion.variant = *fusionVariantFromString(variant);
  return config;
}

LearnedConfig loadFile(const std::filesystem::path& path, int depth) {
  const YAML::Node root = config::loadFile(path);
  LearnedConfig start;
  if (root.IsMap() && root["base"].IsDefined()) {
    const YAML::Node base = root["base"];
    const config::Location at{path.string(), "base"};
    const std::string file = config::readText(base, at);
    if (depth >= 8) at.fail(base, "chain deeper than 8 files (a cycle?)");
    start = loadFile(path.parent_path() / file, depth + 1);
  }
  return parseOnto(root, path.string(), start, true);
}

}  // namespace

LearnedConfig parseLearnedConfig(const std::string& yaml_text, const std::string& source_name,
                                 const LearnedConfig& start) {
  return parseOnto(config::loadText(yaml_text, source_name), source_name, start, false);
}

LearnedConfig loadLearnedConfig(const std::filesystem::path& path) { return loadFile(path, 0); }

void validateLearnedConfig(const LearnedConfig& config, const std::string& source_name) {
  LearnedConfig copy = config;  // the schema binds mutable pointers; validating reads only
  std::string variant = toString(copy.network.fusion.variant);
  schema(copy, &variant, false).validate(source_name);
}

std::string toYaml(const LearnedConfig& config) {
  LearnedConfig copy = config;
  std::string variant = toString(copy.network.fusion.variant);
  return schema(copy, &variant, false).print();
}

}  // namespace ssf::learned
