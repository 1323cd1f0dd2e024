// Typed scalar readers of the experiment YAML (see yaml_context.h).
#include "yaml_context.h"

#include "ssf/core/config_reader.h"

namespace ssf::experiment::yaml_detail {

void Context::fail(const YAML::Node& node, const std::string& key, const std::string& problem) const {
  config::Location{source, key}.fail(node, problem);
}

std::filesystem::path Context::resolve(const std::string& path) const {
  const std::filesystem::path p(path);
  return p.is_absolute() || base_dir.empty() ? p : base_dir / p;
}

std::string text(const Context& ctx, const YAML::Node& node, const std::string& key) {
  return config::readText(node, {ctx.source, key});
}

bool boolean(const Context& ctx, const YAML::Node& node, const std::string& key) {
  return config::readFlag(node, {ctx.source, key});
}

double number(const Context& ctx, const YAML::Node& node, const std::string& key, double min, double max) {
  return config::readReal(node, {ctx.source, key}, min, max);
}

std::uint64_t unsignedInt(const Context& ctx, const YAML::Node& node, const std::string& key) {
  return config::readUnsigned(node, {ctx.source, key});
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

}  // namespace ssf::experiment::yaml_detail
