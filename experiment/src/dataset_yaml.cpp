// `datasets:` entries of the experiment YAML: simulated, folder or real_motion.
#include <cstdio>
#include <filesystem>
#include <string>

#include "yaml_sections.h"

namespace ssf::experiment::yaml_detail {
namespace {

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

void parseSimulated(const Context& ctx, const YAML::Node& node, const std::string& where, DatasetSpec& d) {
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
}

void parseFolder(const Context& ctx, const YAML::Node& node, const std::string& where, DatasetSpec& d) {
  d.kind = DatasetSpec::Kind::kFolder;
  if (!node["path"]) ctx.fail(node, where + ".path", "is required for a folder dataset");
  d.path = ctx.resolve(text(ctx, node["path"], where + ".path"));
  d.profile = node["profile"] ? text(ctx, node["profile"], where + ".profile") : d.name;
  if (node["optional"]) d.optional = boolean(ctx, node["optional"], where + ".optional");
  for (const char* key : {"seed", "duration_s", "resolution", "simulator_config"}) {
    if (node[key]) ctx.fail(node[key], where + "." + key, "is for kind: simulated");
  }
  requirePresent(ctx, node["path"], where + ".path", d.path, d.optional);
}

void parseRealMotion(const Context& ctx, const YAML::Node& node, const std::string& where, DatasetSpec& d) {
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
}

}  // namespace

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
    parseSimulated(ctx, node, where, d);
  } else if (kind == "folder") {
    parseFolder(ctx, node, where, d);
  } else if (kind == "real_motion") {
    parseRealMotion(ctx, node, where, d);
  } else {
    ctx.fail(node["kind"], where + ".kind", "must be simulated, real_motion or folder, got '" + kind + "'");
  }
  return d;
}

}  // namespace ssf::experiment::yaml_detail
