#include "ssf/datasets/csv_reader.h"

#include <charconv>
#include <cmath>

#include "ssf/core/input_error.h"

namespace ssf {
namespace {
std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}
}  // namespace

CsvReader::CsvReader(std::string path, Separator separator)
    : path_(std::move(path)), separator_(separator), in_(path_) {
  if (!in_) throw InputError(path_, 0, "", "cannot open file");
}

bool CsvReader::next() {
  while (std::getline(in_, line_)) {
    ++line_number_;
    const std::string_view content = trim(line_);
    if (content.empty() || content.front() == '#') continue;
    fields_.clear();
    if (separator_ == Separator::kComma) {
      std::size_t start = 0;
      while (true) {
        const std::size_t comma = content.find(',', start);
        fields_.push_back(trim(content.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
        if (comma == std::string_view::npos) break;
        start = comma + 1;
      }
    } else {
      std::size_t start = 0;
      while (start < content.size()) {
        const std::size_t begin = content.find_first_not_of(" \t", start);
        if (begin == std::string_view::npos) break;
        const std::size_t end = content.find_first_of(" \t", begin);
        fields_.push_back(content.substr(begin, end == std::string_view::npos ? std::string_view::npos : end - begin));
        start = end == std::string_view::npos ? content.size() : end;
      }
    }
    return true;
  }
  if (in_.bad()) throw InputError(path_, line_number_, "", "read error");
  return false;
}

std::string_view CsvReader::text(std::size_t i) const {
  if (i >= fields_.size()) fail("column " + std::to_string(i + 1), "missing (line has " + std::to_string(fields_.size()) + " fields)");
  return fields_[i];
}

void CsvReader::expectFields(const std::vector<std::string_view>& names) const {
  if (fields_.size() == names.size()) return;
  const std::string field = fields_.size() < names.size() ? std::string(names[fields_.size()]) : "";
  fail(field, "expected " + std::to_string(names.size()) + " fields, found " + std::to_string(fields_.size()) +
                  (fields_.size() < names.size() ? " (truncated row)" : " (extra fields)"));
}

void CsvReader::expectAtLeast(std::size_t count, std::string_view what) const {
  if (fields_.size() >= count) return;
  fail(what, "expected at least " + std::to_string(count) + " fields, found " + std::to_string(fields_.size()));
}

std::int64_t CsvReader::int64(std::size_t i, std::string_view name) const {
  const std::string_view s = text(i);
  std::int64_t value = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size()) {
    fail(name, "'" + std::string(s) + "' is not an integer");
  }
  return value;
}

double CsvReader::number(std::size_t i, std::string_view name) const {
  const std::string_view s = text(i);
  // from_chars: locale-independent, no copy, and exact (round-to-nearest) like strtod.
  std::string_view digits = s;
  if (!digits.empty() && digits.front() == '+') {
    digits.remove_prefix(1);
    if (!digits.empty() && digits.front() == '-') fail(name, "'" + std::string(s) + "' is not a number");
  }
  double value = 0.0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (digits.empty() || end != digits.data() + digits.size() || ec == std::errc::invalid_argument) {
    fail(name, "'" + std::string(s) + "' is not a number");
  }
  if (ec == std::errc::result_out_of_range || !std::isfinite(value)) fail(name, "'" + std::string(s) + "' is out of range or not finite");
  return value;
}

void CsvReader::fail(std::string_view field, const std::string& problem) const {
  throw InputError(path_, line_number_, std::string(field), problem);
}

}  // namespace ssf
