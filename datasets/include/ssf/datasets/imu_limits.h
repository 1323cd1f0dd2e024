#pragma once
// Plausibility limits for IMU readings. A finite but physically impossible value
// (1e300 m/s^2, a unit mix-up giving 1e4) would otherwise be integrated into a
// diverged or NaN trajectory with exit 0, so the readers refuse it at its line.
//
// The limit is the sensor's full-scale range per axis when its sensor.yaml states
// one (optional keys accelerometer_range [m/s^2] and gyroscope_range [rad/s]);
// otherwise generous physical bounds no VIO platform reaches: 50 g (MEMS parts
// stop at 16-24 g, crash sensors at ~200 g but those are no VIO input) and
// 50 rad/s (~2900 deg/s; consumer gyros stop at 2000 deg/s = 35 rad/s).
#include <string>
#include <string_view>

namespace ssf {

class CsvReader;

inline constexpr double kStandardGravity = 9.80665;                     // [m/s^2]
inline constexpr double kDefaultAccelLimit = 50.0 * kStandardGravity;   // [m/s^2] per axis
inline constexpr double kDefaultGyroLimit = 50.0;                       // [rad/s] per axis

struct ImuLimits {
  double accel_mps2 = kDefaultAccelLimit;  ///< largest plausible |a| per axis [m/s^2]
  double gyro_radps = kDefaultGyroLimit;   ///< largest plausible |w| per axis [rad/s]
  bool accel_from_sensor = false;          ///< true: the sensor.yaml's accelerometer_range
  bool gyro_from_sensor = false;           ///< true: the sensor.yaml's gyroscope_range
};

enum class ImuQuantity { kAngularRate, kAcceleration };

/// Refuses `value` (field `field` of the reader's current line) when its magnitude
/// exceeds the limit for `quantity`, with an InputError naming file:line:field.
void requirePlausibleImu(const CsvReader& csv, std::string_view field, double value, ImuQuantity quantity,
                         const ImuLimits& limits);

}  // namespace ssf
