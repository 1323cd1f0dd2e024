#include "ssf/datasets/imu_limits.h"

#include <charconv>
#include <cmath>

#include "ssf/datasets/csv_reader.h"

namespace ssf {
namespace {
std::string shortest(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}
}  // namespace

void requirePlausibleImu(const CsvReader& csv, std::string_view field, double value, ImuQuantity quantity,
                         const ImuLimits& limits) {
  const bool accel = quantity == ImuQuantity::kAcceleration;
  const double limit = accel ? limits.accel_mps2 : limits.gyro_radps;
  if (std::abs(value) <= limit) return;
  const std::string unit = accel ? " m/s^2" : " rad/s";
  const bool stated = accel ? limits.accel_from_sensor : limits.gyro_from_sensor;
  const std::string source =
      stated ? std::string(accel ? "the accelerometer_range" : "the gyroscope_range") + " its sensor.yaml states"
             : std::string("the plausible bound ") + (accel ? "(50 g" : "(50 rad/s") +
                   "; state the sensor's own as " + (accel ? "accelerometer_range" : "gyroscope_range") +
                   " in sensor.yaml)";
  csv.fail(field, (accel ? "acceleration " : "angular rate ") + shortest(value) + unit + " is beyond +-" +
                      shortest(limit) + unit + ", " + source + "; a unit mix-up or a corrupt row?");
}

}  // namespace ssf
