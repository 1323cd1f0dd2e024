#include "cli_values.h"

#include <charconv>
#include <cmath>
#include <string_view>

#include "ssf/core/input_error.h"

namespace ssf::cli {
namespace {

std::string shortest(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

/// Digits only, and the value they spell fits 64 bits.
bool parseDigits(std::string_view text, std::uint64_t* value) {
  if (text.empty() || text.find_first_not_of("0123456789") != std::string_view::npos) return false;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), *value);
  return ec == std::errc() && end == text.data() + text.size();
}

}  // namespace

CLI::Validator WholeNumber(std::uint64_t min, std::uint64_t max) {
  const std::string range = "[" + std::to_string(min) + ", " + std::to_string(max) + "]";
  return CLI::Validator(
      [min, max, range](std::string& text) -> std::string {
        if (!text.empty() && text[0] == '-') return "must not be negative, got '" + text + "'";
        if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) {
          return "must be a whole number (digits only), got '" + text + "'";
        }
        std::uint64_t value = 0;
        if (!parseDigits(text, &value) || value < min || value > max) return "must be in " + range + ", got " + text;
        return {};
      },
      "UINT in " + range, "WholeNumber");
}

CLI::Validator FiniteNumber(double min, double max) {
  const std::string range = "[" + shortest(min) + ", " + shortest(max) + "]";
  return CLI::Validator(
      [min, max, range](std::string& text) -> std::string {
        double value = 0.0;
        std::string_view digits = text;
        if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
        const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
        if (digits.empty() || end != digits.data() + digits.size() || ec == std::errc::invalid_argument) {
          return "must be a number, got '" + text + "'";
        }
        if (ec == std::errc::result_out_of_range || !std::isfinite(value)) return "must be finite, got '" + text + "'";
        if (!(value >= min && value <= max)) return "must be in " + range + ", got " + text;
        return {};
      },
      "NUMBER in " + range, "FiniteNumber");
}

bool parseImageSize(const std::string& text, int* width, int* height) {
  const std::size_t x = text.find_first_of("xX");
  if (x == std::string::npos) return false;
  std::uint64_t w = 0, h = 0;
  if (!parseDigits(std::string_view(text).substr(0, x), &w) || !parseDigits(std::string_view(text).substr(x + 1), &h)) {
    return false;
  }
  const auto in_range = [](std::uint64_t side) { return side >= kMinImageSide && side <= kMaxImageSide; };
  if (!in_range(w) || !in_range(h)) return false;
  *width = static_cast<int>(w);
  *height = static_cast<int>(h);
  return true;
}

CLI::Validator ImageSize() {
  const std::string rule = "WxH with " + std::to_string(kMinImageSide) + ".." + std::to_string(kMaxImageSide) +
                           " pixels each";
  return CLI::Validator(
      [rule](std::string& text) -> std::string {
        int w = 0, h = 0;
        return parseImageSize(text, &w, &h) ? std::string() : "must be " + rule + ", got '" + text + "'";
      },
      rule, "ImageSize");
}

void requireGiven(const std::string& value, const std::string& name) {
  if (value.empty()) throw InputError("command line", 0, name, "is required");
}

CLI::Option* addPrintConfigFlag(CLI::App* command, bool* flag) {
  return command->add_flag("--print-config", *flag,
                           "Print the effective settings (defaults and the files given) as YAML and exit");
}

}  // namespace ssf::cli
