#pragma once
// What the experiment reader's parts share: the parsing context (file name for errors,
// folder relative paths start from) and typed, range-checked readers, which are the
// configuration reader's (ssf/core/config_reader.h) with the key spelled per call.
#include <cstdint>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace ssf::experiment::yaml_detail {

struct Context {
  std::string source;
  std::filesystem::path base_dir;

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key, const std::string& problem) const;
  std::filesystem::path resolve(const std::string& path) const;
};

std::string text(const Context& ctx, const YAML::Node& node, const std::string& key);
bool boolean(const Context& ctx, const YAML::Node& node, const std::string& key);
/// A number in [min, max].
double number(const Context& ctx, const YAML::Node& node, const std::string& key, double min, double max);
std::uint64_t unsignedInt(const Context& ctx, const YAML::Node& node, const std::string& key);
std::vector<std::string> stringList(const Context& ctx, const YAML::Node& node, const std::string& key);
/// A non-empty list of numbers in [min, 1e9].
std::vector<double> numberList(const Context& ctx, const YAML::Node& node, const std::string& key, double min);
/// Rejects keys not in `known` (typos must not be silently ignored).
void checkKeys(const Context& ctx, const YAML::Node& map, const std::string& where, const std::set<std::string>& known);

}  // namespace ssf::experiment::yaml_detail
