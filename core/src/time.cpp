// Exact conversions between decimal seconds and nanoseconds (see time.h).
#include "ssf/core/time.h"

#include <cstdint>

namespace ssf {

std::optional<TimestampNs> parseSecondsAsNs(std::string_view text) {
  std::size_t i = 0;
  bool negative = false;
  if (i < text.size() && (text[i] == '-' || text[i] == '+')) negative = text[i++] == '-';
  // Significant digits (leading zeros dropped) and the power of ten they are scaled by.
  std::string digits;
  std::int64_t exponent = 0;
  bool any_digit = false;
  for (; i < text.size() && text[i] >= '0' && text[i] <= '9'; ++i) {
    any_digit = true;
    if (!digits.empty() || text[i] != '0') digits.push_back(text[i]);
  }
  if (i < text.size() && text[i] == '.') {
    for (++i; i < text.size() && text[i] >= '0' && text[i] <= '9'; ++i) {
      any_digit = true;
      if (!digits.empty() || text[i] != '0') digits.push_back(text[i]);
      --exponent;
    }
  }
  if (!any_digit) return std::nullopt;
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    bool exponent_negative = false;
    if (i < text.size() && (text[i] == '-' || text[i] == '+')) exponent_negative = text[i++] == '-';
    if (i == text.size()) return std::nullopt;
    std::int64_t e = 0;
    for (; i < text.size() && text[i] >= '0' && text[i] <= '9'; ++i) {
      if (e < 100'000) e = 10 * e + (text[i] - '0');  // saturate: anything this large is out of range anyway
    }
    exponent += exponent_negative ? -e : e;
  }
  if (i != text.size()) return std::nullopt;
  if (digits.empty()) return TimestampNs{0};

  // value [ns] = digits * 10^(exponent + 9)
  const std::int64_t scale = exponent + 9;
  const std::int64_t digit_count = static_cast<std::int64_t>(digits.size());
  std::string kept = digits;
  bool round_up = false;
  if (scale < 0) {
    if (-scale > digit_count) return TimestampNs{0};
    const std::size_t keep = static_cast<std::size_t>(digit_count + scale);
    round_up = digits[keep] >= '5';
    kept = digits.substr(0, keep);
  } else {
    if (digit_count + scale > 19) return std::nullopt;
    kept.append(static_cast<std::size_t>(scale), '0');
  }
  // At most 19 digits (+1 from rounding) always fit in uint64 (max 1.8e19).
  if (kept.size() > 19) return std::nullopt;
  std::uint64_t magnitude = 0;
  for (const char c : kept) magnitude = magnitude * 10 + static_cast<std::uint64_t>(c - '0');
  if (round_up) magnitude += 1;
  const auto limit = static_cast<std::uint64_t>(std::numeric_limits<TimestampNs>::max());
  if (magnitude > limit) return std::nullopt;
  const auto value = static_cast<TimestampNs>(magnitude);
  return negative ? -value : value;
}

std::string formatNsAsSeconds(TimestampNs t_ns) {
  // Work on the magnitude as unsigned so that INT64_MIN is representable.
  const bool negative = t_ns < 0;
  const std::uint64_t magnitude =
      negative ? static_cast<std::uint64_t>(-(t_ns + 1)) + 1u : static_cast<std::uint64_t>(t_ns);
  const std::uint64_t seconds = magnitude / 1'000'000'000u;
  std::string fraction = std::to_string(magnitude % 1'000'000'000u);
  fraction.insert(0, 9 - fraction.size(), '0');
  return (negative ? "-" : "") + std::to_string(seconds) + "." + fraction;
}

}  // namespace ssf
