#pragma once
// Everything one simulated sequence depends on, read from one YAML file
// (config/simulator/{car,mav,handheld}.yaml). Every random choice is drawn from `seed`.
//
// Motion profiles and their ranges (documented in simulator/README.md too):
//  - car (KITTI-like): planar drive along a street canyon with 90-degree turns; cruise
//    speed 5-15 m/s per street, slowing to sqrt(lateral_accel_max * turn_radius) in turns
//    and to 0 at random stops; heading follows the velocity; pitch and roll < ~2 deg from
//    the accelerations plus road roughness. IMU 100 Hz, camera 10 Hz.
//  - mav (EuRoC-like): agile 3-D flight inside a room or hall; speed <= 2 m/s and body
//    rate <= 1.5 rad/s (enforced by time-scaling); attitude tilts with the acceleration
//    like a quadrotor's thrust. IMU 200 Hz, camera 20 Hz.
//  - handheld (PennCOSYVIO-like): walking 1-1.5 m/s along corridors and open campus with
//    a vertical step bob and lateral sway at the step frequency, small head/hand
//    rotations. IMU 100 Hz, camera 10 Hz.
//
// Frames: body B = IMU, x forward, y left, z up (at rest B is level). The camera C
// (x right, y down, z forward) looks along body x by default: R_B_C = [0 0 1; -1 0 0; 0 -1 0],
// then rotated by camera.rpy_deg (roll-pitch-yaw about the body axes) and placed at
// camera.position_B. Time: t_imu = t_cam + camera.time_offset_ns; images are stamped in
// the camera clock and rendered at the body pose of time t_cam + offset.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ssf/estimator/camera.h"
#include "ssf/estimator/imu.h"
#include "ssf/core/se3.h"
#include "ssf/core/time.h"
#include "ssf/simulator/renderer.h"

namespace ssf::simulator {

enum class MotionProfile { kCar, kMav, kHandheld };
/// "car" | "mav" | "handheld".
std::optional<MotionProfile> motionProfileFromString(const std::string& name);
std::string toString(MotionProfile profile);

struct CameraOptions {
  int width = 256;                     ///< [px]
  int height = 128;                    ///< [px]
  double horizontal_fov_deg = 90.0;    ///< pinhole field of view across the width [deg]
  DistortionModel distortion = DistortionModel::kNone;  ///< none | radtan
  std::vector<double> distortion_coeffs;  ///< radtan k1 k2 p1 p2
  double rate_hz = 20.0;               ///< frame rate [Hz]
  Eigen::Vector3d position_B = Eigen::Vector3d::Zero();  ///< camera centre in B [m]
  Eigen::Vector3d rpy_deg = Eigen::Vector3d::Zero();     ///< rotation of C away from the forward mount [deg]
  TimestampNs time_offset_ns = 0;      ///< td: t_imu = t_cam + td [ns]
  bool color = false;                  ///< write BGR images instead of grayscale
};

struct ImuOptions {
  ImuNoise noise;                      ///< densities [sensor.yaml units] and rate_hz [Hz]
  double gyro_bias_initial_std = 0.0;  ///< std of the initial gyro bias per axis [rad/s]
  double accel_bias_initial_std = 0.0; ///< std of the initial accel bias per axis [m/s^2]
  bool add_noise = true;               ///< false: exact readings
};

struct CarOptions {
  double speed_min_mps = 5.0;          ///< slowest cruise speed of a street [m/s]
  double speed_max_mps = 15.0;         ///< fastest cruise speed of a street [m/s]
  double accel_max_mps2 = 2.0;         ///< longitudinal acceleration limit [m/s^2]
  double decel_max_mps2 = 3.0;         ///< braking limit [m/s^2]
  double lateral_accel_max_mps2 = 3.0; ///< sets the turn speed [m/s^2]
  double turn_radius_m = 14.0;         ///< radius of the rounded 90-degree turns [m]
  double stop_probability = 0.3;       ///< chance that a street has a stop in it [0, 1]
  double stop_duration_min_s = 2.0;    ///< [s]
  double stop_duration_max_s = 5.0;    ///< [s]
  double pitch_per_accel = 0.008;      ///< nose-down pitch per m/s^2 of braking [rad/(m/s^2)]
  double roll_per_lateral_accel = 0.01;///< outward roll per m/s^2 of lateral acceleration [rad/(m/s^2)]
  double road_roughness_rad = 0.003;   ///< amplitude of pitch/roll from the road surface [rad]
  double imu_height_m = 1.0;           ///< height of B over the road [m]
  double block_length_min_m = 70.0;    ///< shortest straight street [m]
  double block_length_max_m = 180.0;   ///< longest straight street [m]
  double street_half_width_m = 9.0;    ///< centre line to building frontage [m]
  double building_height_min_m = 6.0;  ///< [m]
  double building_height_max_m = 30.0; ///< [m]
  double knot_spacing_s = 0.1;         ///< spline knot spacing [s]
};

struct MavOptions {
  double speed_max_mps = 2.0;          ///< [m/s]
  double angular_rate_max_radps = 1.5; ///< body rate limit [rad/s]
  double room_size_min_m = 8.0;        ///< shortest room side [m]
  double room_size_max_m = 16.0;       ///< longest room side [m]
  double room_height_min_m = 3.5;      ///< [m]
  double room_height_max_m = 6.0;      ///< [m]
  double furniture_count = 24;         ///< boxes along the walls
  double clutter_count = 30;           ///< small boxes and cylinders on the floor
  double knot_spacing_s = 0.05;        ///< spline knot spacing [s]
};

struct HandheldOptions {
  double speed_min_mps = 1.0;          ///< slowest walking speed of a leg [m/s]
  double speed_max_mps = 1.5;          ///< fastest walking speed of a leg [m/s]
  double step_length_m = 0.7;          ///< one step; with the speed it sets the step frequency [m]
  double bob_amplitude_m = 0.02;       ///< vertical bob, twice per stride [m]
  double sway_amplitude_m = 0.025;     ///< lateral sway, once per stride [m]
  double rotation_sway_deg = 1.5;      ///< roll/pitch/yaw sway amplitude [deg]
  double look_around_deg = 8.0;        ///< slow yaw/pitch looking around [deg]
  double camera_height_m = 1.4;        ///< height of B over the floor [m]
  double turn_radius_m = 1.2;          ///< radius of the rounded turns [m]
  double leg_length_min_m = 10.0;      ///< [m]
  double leg_length_max_m = 30.0;      ///< [m]
  double corridor_probability = 0.6;   ///< chance a leg is an indoor corridor, else open campus [0, 1]
  double corridor_width_m = 3.0;       ///< [m]
  double knot_spacing_s = 0.04;        ///< spline knot spacing [s]
};

struct SimulationConfig {
  MotionProfile profile = MotionProfile::kMav;
  std::uint64_t seed = 1;              ///< all randomness: world, motion, IMU noise, pixel noise
  double duration_s = 30.0;            ///< [s]
  double still_start_s = 0.0;          ///< the platform rests this long before the profile's motion eases in (still_start.h); 0 = none [s]
  TimestampNs start_time_ns = 1'000'000'000'000'000'000LL;  ///< timestamp of the first IMU sample [ns]
  CameraOptions camera;
  ImuOptions imu;
  RenderOptions render;
  CarOptions car;
  MavOptions mav;
  HandheldOptions handheld;
};

/// Built-in values of a profile (the same as config/simulator/<profile>.yaml ships).
SimulationConfig defaultSimulationConfig(MotionProfile profile);

/// Reads a profile YAML: `profile` is required, every other key is optional and
/// overrides defaultSimulationConfig(profile). Unknown keys, wrong types and values out
/// of range throw InputError naming the file, the 1-based line and the key path.
SimulationConfig loadSimulationConfig(const std::filesystem::path& path);
/// Same, from text; `file_label` names the source in errors.
SimulationConfig parseSimulationConfig(const std::string& text, const std::string& file_label);
/// Every setting as YAML in the form parseSimulationConfig reads (`ssf simulate --print-config`).
std::string toYaml(const SimulationConfig& config);

/// Camera intrinsics from the options (square pixels, centred principal point).
CameraIntrinsics cameraIntrinsics(const CameraOptions& camera);
/// T_B_C from position_B and rpy_deg about the forward-looking mount.
SE3 cameraExtrinsic(const CameraOptions& camera);

}  // namespace ssf::simulator
