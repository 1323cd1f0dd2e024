#pragma once
// Typed error for configuration and I/O failures at the API boundary.
// The library never exits; only main() turns this into a message and exit code.
#include <cstdint>
#include <stdexcept>
#include <string>

namespace ssf {

/// Bad input: names the file, the 1-based line (0 = the file as a whole) and
/// the field (empty when no single field is at fault).
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::int64_t line, std::string field, const std::string& problem);

  const std::string& file() const { return file_; }
  std::int64_t line() const { return line_; }
  const std::string& field() const { return field_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  std::int64_t line_;
  std::string field_;
  std::string problem_;
};

}  // namespace ssf
