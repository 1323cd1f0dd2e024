#pragma once
// Timestamps: int64 nanoseconds on disk and at every API edge (EuRoC style).
// Convert to double seconds only inside numerical integration.
#include <cmath>
#include <cstdint>

namespace ssf {

using TimestampNs = std::int64_t;  ///< [ns] since an arbitrary epoch

constexpr TimestampNs kNsPerSecond = 1'000'000'000;

/// Nanoseconds -> seconds (for durations and integration steps).
constexpr double nsToSeconds(TimestampNs t_ns) { return static_cast<double>(t_ns) * 1e-9; }

/// Seconds -> nanoseconds, rounded to the nearest nanosecond.
inline TimestampNs secondsToNs(double t_s) { return static_cast<TimestampNs>(std::llround(t_s * 1e9)); }

}  // namespace ssf
