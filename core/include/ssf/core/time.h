#pragma once
// Timestamps: int64 nanoseconds on disk and at every API edge (EuRoC style).
// Convert to double seconds only inside numerical integration.
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace ssf {

using TimestampNs = std::int64_t;  ///< [ns] since an arbitrary epoch

constexpr TimestampNs kNsPerSecond = 1'000'000'000;

/// Nanoseconds -> seconds (for durations and integration steps).
constexpr double nsToSeconds(TimestampNs t_ns) { return static_cast<double>(t_ns) * 1e-9; }

/// Seconds -> nanoseconds, rounded to the nearest nanosecond.
inline TimestampNs secondsToNs(double t_s) { return static_cast<TimestampNs>(std::llround(t_s * 1e9)); }

/// Exact decimal seconds ("12.5", "1403636579.763555527", "1.042283e-01") to ns,
/// rounded half away from zero at the nanosecond; nullopt when the text is not a
/// plain decimal number or does not fit in int64 nanoseconds.
std::optional<TimestampNs> parseSecondsAsNs(std::string_view text);

/// ns -> "s.fffffffff" (always 9 decimals, exact; "-" for negative times).
std::string formatNsAsSeconds(TimestampNs t_ns);

}  // namespace ssf
