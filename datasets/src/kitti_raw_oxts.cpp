// KITTI raw oxts packets, their conversion to poses, and timestamps.txt files.
#include <cmath>
#include <cstdint>

#include <Eigen/Geometry>

#include "ssf/datasets/csv_reader.h"
#include "ssf/datasets/imu_limits.h"
#include "ssf/datasets/kitti_raw.h"
#include "ssf/core/input_error.h"

namespace ssf {
namespace {

constexpr double kEarthRadius = 6378137.0;  // [m] equatorial radius the devkit's Mercator uses
constexpr double kPi = 3.14159265358979323846;
constexpr double kMaxAltitude = 1e6;  // [m]

// Mercator projection of the devkit: x east, y north [m], true to scale at the latitude
// whose cosine is `scale`.
Eigen::Vector2d mercator(double lat_deg, double lon_deg, double scale) {
  const double x = scale * kEarthRadius * lon_deg * kPi / 180.0;
  const double y = scale * kEarthRadius * std::log(std::tan(kPi * (90.0 + lat_deg) / 360.0));
  return {x, y};
}

bool isLeapYear(std::int64_t y) { return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0; }

// Days from 1970-01-01 to the given date (proleptic Gregorian, year >= 1).
std::int64_t daysSinceEpoch(std::int64_t year, int month, int day) {
  static constexpr int kDaysBeforeMonth[12] = {0, 31, 59, 90, 120, 151, 181, 212, 243, 273, 304, 334};
  const auto leap_years_before = [](std::int64_t y) { return (y - 1) / 4 - (y - 1) / 100 + (y - 1) / 400; };
  return 365 * (year - 1970) + (leap_years_before(year) - leap_years_before(1970)) + kDaysBeforeMonth[month - 1] +
         ((month > 2 && isLeapYear(year)) ? 1 : 0) + (day - 1);
}

int daysInMonth(std::int64_t year, int month) {
  static constexpr int kDays[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  return month == 2 && isLeapYear(year) ? 29 : kDays[month - 1];
}

// Exactly `count` decimal digits at text[pos...]; -1 when they are not.
std::int64_t fixedDigits(std::string_view text, std::size_t pos, std::size_t count) {
  if (pos + count > text.size()) return -1;
  std::int64_t value = 0;
  for (std::size_t i = pos; i < pos + count; ++i) {
    if (text[i] < '0' || text[i] > '9') return -1;
    value = 10 * value + (text[i] - '0');
  }
  return value;
}

}  // namespace

Eigen::Matrix3d oxtsRotation(const OxtsPacket& p) {
  return (Eigen::AngleAxisd(p.yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(p.pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(p.roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

OxtsPacket readOxtsPacket(const std::filesystem::path& path) {
  static const std::vector<std::string_view> kNames = {
      "lat", "lon", "alt", "roll", "pitch", "yaw", "vn",  "ve",  "vf",           "vl",           "vu",      "ax",
      "ay",  "az",  "af",  "al",   "au",    "wx",  "wy",  "wz",  "wf",           "wl",           "wu",      "pos_accuracy",
      "vel_accuracy", "navstat", "numsats", "posmode", "velmode", "orimode"};
  CsvReader reader(path.string(), CsvReader::Separator::kWhitespace);
  if (!reader.next()) throw InputError(path.string(), 0, "", "no oxts packet (empty file)");
  reader.expectFields(kNames);
  double v[25];
  for (std::size_t i = 0; i < 25; ++i) v[i] = reader.number(i, kNames[i]);
  int flags[5];
  for (std::size_t i = 0; i < 5; ++i) {
    const std::int64_t value = reader.int64(25 + i, kNames[25 + i]);
    if (value < -1'000'000 || value > 1'000'000) reader.fail(kNames[25 + i], "out of range");
    flags[i] = static_cast<int>(value);
  }
  if (std::abs(v[0]) >= 90.0) reader.fail("lat", "latitude must lie in (-90, 90) degrees");
  if (std::abs(v[1]) > 360.0) reader.fail("lon", "longitude must lie in [-360, 360] degrees");
  // Beyond this the pose arithmetic would overflow; no vehicle is 1000 km up.
  if (std::abs(v[2]) > kMaxAltitude) reader.fail("alt", "altitude beyond +-1e6 m");
  for (std::size_t i = 3; i < 6; ++i) {
    if (std::abs(v[i]) > 2 * kPi + 1e-6) reader.fail(kNames[i], "angle beyond +-2 pi rad (degrees?)");
  }
  // ax..au [m/s^2], wx..wu [rad/s]: the generous bounds (KITTI states no sensor range).
  const ImuLimits limits;
  for (std::size_t i = 11; i < 17; ++i) requirePlausibleImu(reader, kNames[i], v[i], ImuQuantity::kAcceleration, limits);
  for (std::size_t i = 17; i < 23; ++i) requirePlausibleImu(reader, kNames[i], v[i], ImuQuantity::kAngularRate, limits);
  OxtsPacket p;
  p.lat = v[0], p.lon = v[1], p.alt = v[2];
  p.roll = v[3], p.pitch = v[4], p.yaw = v[5];
  p.vn = v[6], p.ve = v[7], p.vf = v[8], p.vl = v[9], p.vu = v[10];
  p.a_B = {v[11], v[12], v[13]};
  p.a_level = {v[14], v[15], v[16]};
  p.w_B = {v[17], v[18], v[19]};
  p.w_level = {v[20], v[21], v[22]};
  p.pos_accuracy = v[23], p.vel_accuracy = v[24];
  p.navstat = flags[0], p.numsats = flags[1], p.posmode = flags[2], p.velmode = flags[3], p.orimode = flags[4];
  if (reader.next()) reader.fail("", "more than one oxts packet in the file");
  return p;
}

std::vector<SE3> oxtsToPoses(const std::vector<OxtsPacket>& packets) {
  std::vector<SE3> poses;
  if (packets.empty()) return poses;
  const double scale = std::cos(packets.front().lat * kPi / 180.0);
  SE3 T_first_inverse;
  poses.reserve(packets.size());
  for (std::size_t i = 0; i < packets.size(); ++i) {
    const Eigen::Vector2d xy = mercator(packets[i].lat, packets[i].lon, scale);
    const SE3 T_ENU_B(oxtsRotation(packets[i]), Eigen::Vector3d(xy.x(), xy.y(), packets[i].alt));
    if (i == 0) T_first_inverse = T_ENU_B.inverse();
    poses.push_back(T_first_inverse * T_ENU_B);
  }
  return poses;
}

std::optional<TimestampNs> parseKittiTimestamp(std::string_view date, std::string_view time) {
  // date: YYYY-MM-DD
  if (date.size() != 10 || date[4] != '-' || date[7] != '-') return std::nullopt;
  const std::int64_t year = fixedDigits(date, 0, 4);
  const std::int64_t month = fixedDigits(date, 5, 2);
  const std::int64_t day = fixedDigits(date, 8, 2);
  if (year < 1900 || year > 2200 || month < 1 || month > 12) return std::nullopt;
  if (day < 1 || day > daysInMonth(year, static_cast<int>(month))) return std::nullopt;
  // time: HH:MM:SS[.f{1,9}]
  if (time.size() < 8 || time[2] != ':' || time[5] != ':') return std::nullopt;
  const std::int64_t hour = fixedDigits(time, 0, 2);
  const std::int64_t minute = fixedDigits(time, 3, 2);
  const std::int64_t second = fixedDigits(time, 6, 2);
  if (hour < 0 || hour > 23 || minute < 0 || minute > 59 || second < 0 || second > 59) return std::nullopt;
  std::int64_t fraction_ns = 0;
  if (time.size() > 8) {
    const std::size_t digits = time.size() - 9;
    if (time[8] != '.' || digits < 1 || digits > 9) return std::nullopt;
    fraction_ns = fixedDigits(time, 9, digits);
    if (fraction_ns < 0) return std::nullopt;
    for (std::size_t i = digits; i < 9; ++i) fraction_ns *= 10;
  }
  const std::int64_t days = daysSinceEpoch(year, static_cast<int>(month), static_cast<int>(day));
  const std::int64_t seconds = ((days * 24 + hour) * 60 + minute) * 60 + second;
  return seconds * kNsPerSecond + fraction_ns;
}

std::vector<TimestampNs> readKittiTimestamps(const std::filesystem::path& path) {
  CsvReader reader(path.string(), CsvReader::Separator::kWhitespace);
  std::vector<TimestampNs> stamps;
  while (reader.next()) {
    reader.expectFields({"date", "time"});
    const auto t_ns = parseKittiTimestamp(reader.text(0), reader.text(1));
    if (!t_ns) {
      reader.fail("timestamp", "'" + std::string(reader.text(0)) + " " + std::string(reader.text(1)) +
                                   "' is not a valid 'YYYY-MM-DD HH:MM:SS.fffffffff' UTC time");
    }
    stamps.push_back(*t_ns);
  }
  return stamps;
}

}  // namespace ssf
