#pragma once
// A small valid EuRoC ASL folder written from text, so each reader test can break
// exactly one thing and know the file and line it broke.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "test_data.h"

namespace ssf::test {

inline constexpr const char* kCameraSensorYaml = R"(%YAML:1.0
# General sensor definitions.
sensor_type: camera
comment: VI-Sensor cam0 (MT9M034)

# Sensor extrinsics wrt. the body-frame.
T_BS:
  cols: 4
  rows: 4
  data: [0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975,
         0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768,
        -0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949,
         0.0, 0.0, 0.0, 1.0]

# Camera specific definitions.
rate_hz: 20
resolution: [752, 480]
camera_model: pinhole
intrinsics: [458.654, 457.296, 367.215, 248.375] #fu, fv, cu, cv
distortion_model: radial-tangential
distortion_coefficients: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]
)";

inline constexpr const char* kImuSensorYaml = R"(%YAML:1.0
#Default imu sensor yaml file
sensor_type: imu
comment: VI-Sensor IMU (ADIS16448)

# Sensor extrinsics wrt. the body-frame.
T_BS:
  cols: 4
  rows: 4
  data: [1.0, 0.0, 0.0, 0.0,
         0.0, 1.0, 0.0, 0.0,
         0.0, 0.0, 1.0, 0.0,
         0.0, 0.0, 0.0, 1.0]
rate_hz: 200

# inertial sensor noise model parameters (static)
gyroscope_noise_density: 1.6968e-04     # [ rad / s / sqrt(Hz) ]   ( gyro "white noise" )
gyroscope_random_walk: 1.9393e-05       # [ rad / s^2 / sqrt(Hz) ] ( gyro bias diffusion )
accelerometer_noise_density: 2.0000e-3  # [ m / s^2 / sqrt(Hz) ]   ( accel "white noise" )
accelerometer_random_walk: 3.0000e-3    # [ m / s^3 / sqrt(Hz) ].  ( accel bias diffusion )
)";

/// Data rows start on line 2 of each data.csv (line 1 is the header).
struct EurocFixture {
  std::filesystem::path root;  ///< holds mav0/
  std::filesystem::path mav0;

  std::vector<std::string> camera_rows = {"1000000000,1000000000.png", "1050000000,1050000000.png",
                                          "1100000000,1100000000.png"};
  std::vector<std::string> imu_rows = {
      "1000000000,0.01,-0.02,0.03,9.81,0.1,-0.2", "1005000000,0.011,-0.021,0.031,9.8,0.11,-0.21",
      "1010000000,0.012,-0.022,0.032,9.79,0.12,-0.22", "1015000000,0.013,-0.023,0.033,9.78,0.13,-0.23",
      "1020000000,0.014,-0.024,0.034,9.77,0.14,-0.24"};
  std::vector<std::string> gt_rows = {
      "1000000000,0.1,0.2,0.3,1,0,0,0,0.01,0.02,0.03,-0.002,0.02,0.07,-0.01,0.06,0.03",
      "1010000000,0.2,0.3,0.4,0.9998,0.02,0,0,0.01,0.02,0.03,-0.002,0.02,0.07,-0.01,0.06,0.03",
      "1020000000,0.3,0.4,0.5,0.9992,0.04,0,0,0.01,0.02,0.03,-0.002,0.02,0.07,-0.01,0.06,0.03"};
  bool with_images = true;  ///< create the listed image files (empty; the reader does not decode)

  std::filesystem::path imuCsv() const { return mav0 / "imu0" / "data.csv"; }
  std::filesystem::path cameraCsv() const { return mav0 / "cam0" / "data.csv"; }
  std::filesystem::path groundTruthCsv() const { return mav0 / "state_groundtruth_estimate0" / "data.csv"; }

  /// Writes the folder under a fresh temp dir and returns its root.
  std::filesystem::path write(const std::string& tag) {
    root = makeTempDir(tag);
    mav0 = root / "mav0";
    std::filesystem::create_directories(mav0 / "cam0" / "data");
    std::filesystem::create_directories(mav0 / "imu0");
    std::filesystem::create_directories(mav0 / "state_groundtruth_estimate0");
    writeFile(mav0 / "cam0" / "sensor.yaml", kCameraSensorYaml);
    writeFile(mav0 / "imu0" / "sensor.yaml", kImuSensorYaml);
    writeCsv(cameraCsv(), "#timestamp [ns],filename", camera_rows);
    writeCsv(imuCsv(),
             "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],a_RS_S_x [m s^-2],"
             "a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]",
             imu_rows);
    writeCsv(groundTruthCsv(), "#time(ns),px,py,pz,qw,qx,qy,qz,vx,vy,vz,bwx,bwy,bwz,bax,bay,baz", gt_rows);
    if (with_images) {
      for (const std::string& row : camera_rows) {
        const auto comma = row.find(',');
        if (comma != std::string::npos) writeFile(mav0 / "cam0" / "data" / row.substr(comma + 1), "");
      }
    }
    return root;
  }

  static void writeFile(const std::filesystem::path& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << text;
  }

  static void writeCsv(const std::filesystem::path& path, const std::string& header,
                       const std::vector<std::string>& rows) {
    std::string text = header + "\n";
    for (const std::string& row : rows) text += row + "\n";
    writeFile(path, text);
  }
};

}  // namespace ssf::test
