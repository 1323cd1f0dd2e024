#pragma once
// Strict checks of command-line numbers, run by CLI11 on the text before it is
// converted: CLI11 alone turns "--seed -1" and "--seed 99999999999999999999" into
// 18446744073709551615 and lets "inf" and "nan" through its ranges. A refusal names
// the option and the reason, and main() exits 2 before any work starts. Bounds are
// those of the experiment YAML (experiment/src/dataset_yaml.cpp) where it has one.
#include <cstdint>
#include <limits>
#include <string>

#include <CLI/CLI.hpp>

namespace ssf::cli {

/// ssf simulate --duration [s]: the experiment YAML's datasets[].duration_s range.
inline constexpr double kMinDurationS = 0.5;
inline constexpr double kMaxDurationS = 3600.0;
/// --resolution WxH: pixels per side, as the experiment YAML's datasets[].resolution.
inline constexpr int kMinImageSide = 16;
inline constexpr int kMaxImageSide = 8192;

/// A whole number in [min, max] written with digits only (no sign, no fraction,
/// no exponent): seeds, counts, indices.
CLI::Validator WholeNumber(std::uint64_t min = 0, std::uint64_t max = std::numeric_limits<std::uint64_t>::max());

/// A finite decimal number in [min, max] (NaN and infinities refused).
CLI::Validator FiniteNumber(double min, double max);

/// "WxH" with kMinImageSide..kMaxImageSide pixels each.
CLI::Validator ImageSize();

/// An option CLI11 cannot mark required because `--print-config` runs without it:
/// throws InputError("command line", 0, name, "is required") when `value` is empty.
void requireGiven(const std::string& value, const std::string& name);

/// Adds `--print-config` to a command: print the settings it would use (defaults and
/// every file given, as YAML in the form the files take) and exit without working.
CLI::Option* addPrintConfigFlag(CLI::App* command, bool* flag);

/// Parses "WxH" as ImageSize() accepts it; false when it does not.
bool parseImageSize(const std::string& text, int* width, int* height);

}  // namespace ssf::cli
