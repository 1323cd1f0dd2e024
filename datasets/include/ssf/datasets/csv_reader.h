#pragma once
// Strict line-oriented reader for the numeric text formats of the field
// (EuRoC CSV, TUM, KITTI poses, KITTI oxts). Every error names file, line and field.
#include <cstdint>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace ssf {

class CsvReader {
 public:
  enum class Separator { kComma, kWhitespace };

  /// Opens `path`; throws InputError when it cannot be opened. Lines whose first
  /// non-blank character is '#' and blank lines are skipped.
  explicit CsvReader(std::string path, Separator separator = Separator::kComma);

  /// Advances to the next data line; false at end of file.
  bool next();

  const std::string& path() const { return path_; }
  std::int64_t lineNumber() const { return line_number_; }  ///< 1-based
  std::size_t fieldCount() const { return fields_.size(); }
  std::string_view text(std::size_t i) const;

  /// Throws unless the line has exactly `names.size()` fields (names used in the message).
  void expectFields(const std::vector<std::string_view>& names) const;
  /// Throws unless the line has at least `count` fields.
  void expectAtLeast(std::size_t count, std::string_view what) const;

  /// Field i as a whole integer (no sign other than '-', no fraction).
  std::int64_t int64(std::size_t i, std::string_view name) const;
  /// Field i as a finite double (NaN and Inf are rejected).
  double number(std::size_t i, std::string_view name) const;

  /// Throws InputError at the current line.
  [[noreturn]] void fail(std::string_view field, const std::string& problem) const;

 private:
  std::string path_;
  Separator separator_;
  std::ifstream in_;
  std::string line_;
  std::int64_t line_number_ = 0;
  std::vector<std::string_view> fields_;
};

}  // namespace ssf
