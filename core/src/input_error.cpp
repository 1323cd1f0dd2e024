#include "ssf/core/input_error.h"

#include <utility>

namespace ssf {
namespace {
// "FILE:LINE: field 'F': problem" — the compiler-style form editors can jump to.
std::string formatInputError(const std::string& file, std::int64_t line, const std::string& field,
                             const std::string& problem) {
  std::string message = file;
  if (line > 0) message += ":" + std::to_string(line);
  message += ": ";
  if (!field.empty()) message += "field '" + field + "': ";
  return message + problem;
}
}  // namespace

InputError::InputError(std::string file, std::int64_t line, std::string field, const std::string& problem)
    : std::runtime_error(formatInputError(file, line, field, problem)),
      file_(std::move(file)),
      line_(line),
      field_(std::move(field)),
      problem_(problem) {}

}  // namespace ssf
