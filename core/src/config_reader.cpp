#include "ssf/core/config_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "ssf/core/input_error.h"

namespace ssf::config {
namespace {

std::string join(const std::string& section, const std::string& key) {
  return section.empty() ? key : section + "." + key;
}

std::string numberText(double value) { return formatReal(value); }

std::string rangeText(double min, double max, const std::string& unit) {
  std::string text = "[" + numberText(min) + ", " + numberText(max) + "]";
  return unit.empty() ? text : text + " " + unit;
}

// Edit distance, for "did you mean" on a misspelt key.
std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

}  // namespace

void Location::fail(const YAML::Node& at, const std::string& problem) const {
  throw InputError(source, lineOf(at), key, problem);
}

Location Location::child(const std::string& sub) const { return {source, join(key, sub)}; }

YAML::Node loadText(const std::string& text, const std::string& source) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(source, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", "YAML syntax: " + e.msg);
  }
}

YAML::Node loadFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), 0, "", "cannot open file");
  std::stringstream text;
  text << in.rdbuf();
  return loadText(text.str(), path.string());
}

std::int64_t lineOf(const YAML::Node& node) {
  if (!node.IsDefined()) return 0;
  return node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
}

std::string formatReal(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

std::string readText(const YAML::Node& node, const Location& at) {
  if (!node.IsScalar()) at.fail(node, "expected a single value");
  return node.Scalar();
}

double readReal(const YAML::Node& node, const Location& at, double min, double max, const std::string& unit) {
  const std::string text = readText(node, at);
  double value = 0.0;
  try {
    value = node.as<double>();
  } catch (const YAML::BadConversion&) {
    at.fail(node, "'" + text + "' is not a number");
  }
  if (!std::isfinite(value)) at.fail(node, "'" + text + "' is not finite");
  if (!(value >= min && value <= max)) at.fail(node, text + " is outside " + rangeText(min, max, unit));
  return value;
}

long long readInteger(const YAML::Node& node, const Location& at, long long min, long long max) {
  const std::string text = readText(node, at);
  long long value = 0;
  const char* end = text.data() + text.size();
  const auto parsed = std::from_chars(text.data(), end, value);
  if (parsed.ec != std::errc() || parsed.ptr != end) {
    // 1e3 and 20.0 are whole numbers too.
    double real = 0.0;
    try {
      real = node.as<double>();
    } catch (const YAML::BadConversion&) {
      at.fail(node, "'" + text + "' is not a whole number");
    }
    if (!std::isfinite(real) || real != std::floor(real)) at.fail(node, "'" + text + "' is not a whole number");
    if (!(real >= static_cast<double>(min) && real <= static_cast<double>(max))) {
      at.fail(node, text + " is outside [" + std::to_string(min) + ", " + std::to_string(max) + "]");
    }
    value = static_cast<long long>(real);
  }
  if (value < min || value > max) {
    at.fail(node, text + " is outside [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  }
  return value;
}

std::uint64_t readUnsigned(const YAML::Node& node, const Location& at) {
  const std::string text = readText(node, at);
  std::uint64_t value = 0;
  const char* end = text.data() + text.size();
  const auto parsed = std::from_chars(text.data(), end, value);
  if (parsed.ec == std::errc::result_out_of_range) at.fail(node, text + " is beyond 18446744073709551615");
  if (parsed.ec != std::errc() || parsed.ptr != end) at.fail(node, "'" + text + "' is not a whole number >= 0");
  return value;
}

bool readFlag(const YAML::Node& node, const Location& at) {
  const std::string text = readText(node, at);
  try {
    return node.as<bool>();
  } catch (const YAML::BadConversion&) {
    at.fail(node, "'" + text + "' is not true or false");
  }
}

TimestampNs readSecondsAsNs(const YAML::Node& node, const Location& at, double min_s, double max_s) {
  readReal(node, at, min_s, max_s, "s");  // type, finiteness and range
  const std::optional<TimestampNs> ns = parseSecondsAsNs(node.Scalar());
  if (!ns) at.fail(node, "'" + node.Scalar() + "' is not a time in seconds");
  return *ns;
}

Schema::Schema(std::string prefix) : prefix_(std::move(prefix)) {}

std::string Schema::fullKey(const std::string& key) const { return join(prefix_, key); }

Schema& Schema::real(std::string key, double* value, double min, double max, std::string unit) {
  auto read = [value, min, max, unit](const YAML::Node& node, const Location& at) {
    *value = readReal(node, at, min, max, unit);
  };
  return custom(std::move(key), read, [value] { return numberText(*value); }, unit);
}

Schema& Schema::integer(std::string key, int* value, int min, int max, std::string unit) {
  auto read = [value, min, max](const YAML::Node& node, const Location& at) {
    *value = static_cast<int>(readInteger(node, at, min, max));
  };
  return custom(std::move(key), read, [value] { return std::to_string(*value); }, unit);
}

Schema& Schema::count(std::string key, std::size_t* value, std::size_t min, std::size_t max, std::string unit) {
  const auto lo = static_cast<long long>(min);
  const auto hi = static_cast<long long>(std::min<std::size_t>(max, std::numeric_limits<long long>::max()));
  auto read = [value, lo, hi](const YAML::Node& node, const Location& at) {
    *value = static_cast<std::size_t>(readInteger(node, at, lo, hi));
  };
  return custom(std::move(key), read, [value] { return std::to_string(*value); }, unit);
}

Schema& Schema::unsignedInteger(std::string key, std::uint64_t* value) {
  auto read = [value](const YAML::Node& node, const Location& at) { *value = readUnsigned(node, at); };
  return custom(std::move(key), read, [value] { return std::to_string(*value); });
}

Schema& Schema::flag(std::string key, bool* value) {
  auto read = [value](const YAML::Node& node, const Location& at) { *value = readFlag(node, at); };
  return custom(std::move(key), read, [value] { return std::string(*value ? "true" : "false"); });
}

Schema& Schema::seconds(std::string key, TimestampNs* value, double min_s, double max_s) {
  auto read = [value, min_s, max_s](const YAML::Node& node, const Location& at) {
    *value = readSecondsAsNs(node, at, min_s, max_s);
  };
  auto print = [value] {
    std::string text = formatNsAsSeconds(*value);  // 9 decimals; the zeros add nothing here
    while (text.back() == '0') text.pop_back();
    if (text.back() == '.') text.pop_back();
    return text;
  };
  return custom(std::move(key), read, print, "s");
}

Schema& Schema::text(std::string key, std::string* value) {
  auto read = [value](const YAML::Node& node, const Location& at) { *value = readText(node, at); };
  // Quoted so that words like "yes" or "" print back as the same string.
  auto print = [value] {
    YAML::Emitter out;
    out << YAML::DoubleQuoted << *value;
    return std::string(out.c_str());
  };
  return custom(std::move(key), read, print);
}

Schema& Schema::word(std::string key, std::string* value, std::vector<std::string> allowed) {
  std::string words;
  for (const std::string& w : allowed) words += (words.empty() ? "" : ", ") + w;
  auto read = [value, allowed, words](const YAML::Node& node, const Location& at) {
    const std::string word = readText(node, at);
    if (std::find(allowed.begin(), allowed.end(), word) == allowed.end()) {
      at.fail(node, "'" + word + "' is not one of: " + words);
    }
    *value = word;
  };
  return custom(std::move(key), read, [value] { return *value; }, "one of: " + words);
}

Schema& Schema::custom(std::string key, std::function<void(const YAML::Node&, const Location&)> read,
                       std::function<std::string()> print, std::string unit) {
  fields_.push_back({std::move(key), std::move(read), std::move(print), std::move(unit)});
  return *this;
}

Schema& Schema::skip(std::string key) {
  fields_.push_back({std::move(key), [](const YAML::Node&, const Location&) {}, nullptr, ""});
  return *this;
}

Schema& Schema::check(std::function<std::optional<FieldProblem>()> problem) {
  checks_.push_back(std::move(problem));
  return *this;
}

const Schema::Field* Schema::find(const std::string& key) const {
  for (const Field& field : fields_) {
    if (field.key == key) return &field;
  }
  return nullptr;
}

bool Schema::isSection(const std::string& key) const {
  return std::any_of(fields_.begin(), fields_.end(),
                     [&](const Field& f) { return f.key.size() > key.size() && f.key.compare(0, key.size() + 1, key + ".") == 0; });
}

void Schema::read(const YAML::Node& map, const std::string& source) const {
  if (!map.IsDefined() || map.IsNull()) return;
  const Location here{source, prefix_};
  if (!map.IsMap()) here.fail(map, "expected a mapping of settings");
  std::vector<std::pair<std::string, YAML::Node>> seen;
  readMap(map, "", source, seen);
  runChecks(map, source, seen);
}

void Schema::readMap(const YAML::Node& map, const std::string& section, const std::string& source,
                     std::vector<std::pair<std::string, YAML::Node>>& seen) const {
  for (const auto& entry : map) {
    const std::string key = join(section, entry.first.Scalar());
    const Location at{source, fullKey(key)};
    const bool repeated = std::any_of(seen.begin(), seen.end(), [&](const auto& s) { return s.first == key; });
    if (repeated) at.fail(entry.first, "given twice");
    if (const Field* field = find(key)) {
      field->read(entry.second, at);
      seen.emplace_back(key, entry.second);
    } else if (isSection(key)) {
      seen.emplace_back(key, entry.second);
      if (entry.second.IsNull()) continue;
      if (!entry.second.IsMap()) at.fail(entry.second, "expected a mapping");
      readMap(entry.second, key, source, seen);
    } else {
      std::string problem = "unknown key";
      const Field* closest = nullptr;
      std::size_t best = 3;  // suggest only near misses
      for (const Field& f : fields_) {
        const std::size_t d = editDistance(f.key, key);
        if (d < best) best = d, closest = &f;
      }
      if (closest) problem += " (did you mean '" + closest->key + "'?)";
      at.fail(entry.first, problem);
    }
  }
}

void Schema::runChecks(const YAML::Node& map, const std::string& source,
                       const std::vector<std::pair<std::string, YAML::Node>>& seen) const {
  for (const auto& check : checks_) {
    const std::optional<FieldProblem> problem = check();
    if (!problem) continue;
    const Location at{source, fullKey(problem->key)};
    for (const auto& [key, node] : seen) {
      if (key == problem->key) at.fail(node, problem->problem);
    }
    at.fail(map, problem->problem);
  }
}

void Schema::validate(const std::string& source) const {
  for (const Field& field : fields_) {
    if (!field.print) continue;
    // A value is valid when its printed form reads back: the reader holds every range.
    const YAML::Node node = YAML::Load(field.print());
    try {
      field.read(node, Location{source, fullKey(field.key)});
    } catch (const InputError& e) {
      throw InputError(source, 0, e.field(), e.problem());
    }
  }
  runChecks(YAML::Node(), source, {});
}

std::string Schema::print(int indent) const {
  // Sections print where their first field is declared, so a section's keys stay together.
  std::ostringstream out;
  std::function<void(const std::string&, int)> printSection = [&](const std::string& section, int depth) {
    std::vector<std::string> done;
    for (const Field& field : fields_) {
      if (!field.print) continue;
      if (!section.empty() && field.key.compare(0, section.size() + 1, section + ".") != 0) continue;
      const std::string rest = section.empty() ? field.key : field.key.substr(section.size() + 1);
      const std::string head = rest.substr(0, rest.find('.'));
      if (std::find(done.begin(), done.end(), head) != done.end()) continue;
      done.push_back(head);
      out << std::string(static_cast<std::size_t>(depth), ' ') << head << ":";
      if (head == rest) {
        out << " " << field.print();
        if (!field.unit.empty()) out << "  # " << field.unit;
        out << "\n";
      } else {
        out << "\n";
        printSection(join(section, head), depth + 2);
      }
    }
  };
  printSection("", indent);
  return out.str();
}

}  // namespace ssf::config
