#pragma once
// The one configuration reader every YAML file of ssf goes through. A reader declares
// its settings once, as a Schema of typed fields bound to an options struct (key, range,
// unit, the enum's words); the same declaration reads a YAML mapping, rejects unknown
// keys, wrong types and out-of-range values with file:line:key (InputError), and prints
// the current values back in the form it reads (`ssf <command> --print-config`).
//
//   MsckfOptions o;
//   config::Schema s("msckf");
//   s.integer("max_clones", &o.max_clones, 2, 1000)
//    .real("triangulation.max_depth_m", &o.triangulation.max_depth_m, 1e-3, 1e6, "m");
//   s.read(config::loadFile(path)["msckf"], path);
//
// Dotted keys are nested mappings (`triangulation: {max_depth_m: 60}`). Lists, matrices
// and other shapes are `custom` fields: their reader gets the node and a Location to
// fail with, so they report errors the same way.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "ssf/core/field_problem.h"
#include "ssf/core/time.h"

namespace ssf::config {

/// Where a value sits: the document's name (a file path) and the full dotted key.
struct Location {
  std::string source;
  std::string key;

  /// Throws InputError(source, the node's 1-based line, key, problem).
  [[noreturn]] void fail(const YAML::Node& at, const std::string& problem) const;
  Location child(const std::string& sub) const;
};

/// Loads a YAML document; an unreadable file or a syntax error is an InputError naming
/// the file (and line).
YAML::Node loadFile(const std::filesystem::path& path);
YAML::Node loadText(const std::string& text, const std::string& source);

/// The 1-based line of a node, 0 when it has none (a node the document lacks).
std::int64_t lineOf(const YAML::Node& node);

/// Strict scalar readers with the schema's messages, for readers of other shapes.
double readReal(const YAML::Node& node, const Location& at, double min, double max, const std::string& unit = "");
long long readInteger(const YAML::Node& node, const Location& at, long long min, long long max);
std::uint64_t readUnsigned(const YAML::Node& node, const Location& at);
bool readFlag(const YAML::Node& node, const Location& at);
/// A time in seconds read exactly to the nanosecond ("1000000000.000000001" does not
/// round through a double; parseSecondsAsNs), in [min_s, max_s].
TimestampNs readSecondsAsNs(const YAML::Node& node, const Location& at, double min_s, double max_s);
std::string readText(const YAML::Node& node, const Location& at);

/// Shortest text that reads back as exactly `value`.
std::string formatReal(double value);

class Schema {
 public:
  /// `prefix` is the section the schema reads, used in error keys ("msckf" ->
  /// "msckf.max_clones"); empty for a document's top level.
  explicit Schema(std::string prefix = "");

  Schema& real(std::string key, double* value, double min, double max, std::string unit = "");
  Schema& integer(std::string key, int* value, int min, int max, std::string unit = "");
  Schema& count(std::string key, std::size_t* value, std::size_t min, std::size_t max, std::string unit = "");
  Schema& unsignedInteger(std::string key, std::uint64_t* value);  ///< 0 .. 2^64-1, e.g. a seed
  Schema& flag(std::string key, bool* value);
  /// A time kept in nanoseconds, written in seconds (readSecondsAsNs).
  Schema& seconds(std::string key, TimestampNs* value, double min_s, double max_s);
  Schema& text(std::string key, std::string* value);
  /// A word from a fixed list, kept as text.
  Schema& word(std::string key, std::string* value, std::vector<std::string> allowed);
  /// An enum by its words; `toString(Enum)` must give each value's word.
  template <typename Enum>
  Schema& choice(std::string key, Enum* value, const std::vector<Enum>& all);
  /// Any other shape: `read` parses the node (failing through the Location), `print`
  /// gives its YAML text on one line (flow style).
  Schema& custom(std::string key, std::function<void(const YAML::Node&, const Location&)> read,
                 std::function<std::string()> print, std::string unit = "");
  /// A key read elsewhere (e.g. a preset the caller applies first): accepted, not printed.
  Schema& skip(std::string key);
  /// A check over several fields, run after a read; the error cites the key it names.
  Schema& check(std::function<std::optional<FieldProblem>()> problem);

  /// Reads a mapping into the bound values. An absent or null node reads nothing.
  void read(const YAML::Node& map, const std::string& source) const;
  /// Checks the bound values as read() would (ranges, words, checks) for options built
  /// in code; an error names `source`, line 0 and the key.
  void validate(const std::string& source) const;
  /// The bound values as YAML in the form read() takes, indented by `indent` spaces,
  /// units as comments.
  std::string print(int indent = 0) const;
  /// The full key of a field in error messages.
  std::string fullKey(const std::string& key) const;

 private:
  struct Field {
    std::string key;  ///< dotted, relative to the schema
    std::function<void(const YAML::Node&, const Location&)> read;
    std::function<std::string()> print;  ///< empty for skipped keys
    std::string unit;
  };

  const Field* find(const std::string& key) const;
  bool isSection(const std::string& key) const;
  void readMap(const YAML::Node& map, const std::string& section, const std::string& source,
               std::vector<std::pair<std::string, YAML::Node>>& seen) const;
  void runChecks(const YAML::Node& map, const std::string& source,
                 const std::vector<std::pair<std::string, YAML::Node>>& seen) const;

  std::string prefix_;
  std::vector<Field> fields_;
  std::vector<std::function<std::optional<FieldProblem>()>> checks_;
};

template <typename Enum>
Schema& Schema::choice(std::string key, Enum* value, const std::vector<Enum>& all) {
  std::string words;
  for (Enum e : all) words += (words.empty() ? "" : ", ") + toString(e);
  auto read = [value, all, words](const YAML::Node& node, const Location& at) {
    const std::string word = readText(node, at);
    for (Enum e : all) {
      if (toString(e) == word) {
        *value = e;
        return;
      }
    }
    at.fail(node, "'" + word + "' is not one of: " + words);
  };
  return custom(std::move(key), read, [value] { return toString(*value); }, "one of: " + words);
}

}  // namespace ssf::config
