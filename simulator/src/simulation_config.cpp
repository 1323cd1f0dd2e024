#include "ssf/simulator/simulation_config.h"

#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>

#include "ssf/core/config_reader.h"
#include "ssf/core/input_error.h"
#include "ssf/core/so3.h"

namespace ssf::simulator {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

// A three-vector as a flow list [x, y, z], every entry in [lo, hi].
void vector3(config::Schema& s, const std::string& key, Eigen::Vector3d* v, double lo, double hi, const char* unit) {
  auto read = [v, lo, hi, unit = std::string(unit)](const YAML::Node& node, const config::Location& at) {
    if (!node.IsSequence() || node.size() != 3) at.fail(node, "must be a list of 3 numbers");
    for (std::size_t i = 0; i < 3; ++i) (*v)[static_cast<Eigen::Index>(i)] = config::readReal(node[i], at, lo, hi, unit);
  };
  auto print = [v] {
    return "[" + config::formatReal(v->x()) + ", " + config::formatReal(v->y()) + ", " + config::formatReal(v->z()) + "]";
  };
  s.custom(key, read, print, unit);
}

// `lower` must not exceed `upper`: the error cites the upper key, the one read second.
void ordered(config::Schema& s, const std::string& lower_key, const double* lower, const std::string& upper_key,
             const double* upper) {
  s.check([=]() -> std::optional<config::FieldProblem> {
    if (*upper >= *lower) return std::nullopt;
    return config::FieldProblem{upper_key, "must be >= " + lower_key + " (" + config::formatReal(*lower) + ")"};
  });
}

void declareCamera(config::Schema& s, CameraOptions& c) {
  s.integer("camera.width", &c.width, 16, 8192, "px")
      .integer("camera.height", &c.height, 16, 8192, "px")
      .real("camera.horizontal_fov_deg", &c.horizontal_fov_deg, 20.0, 150.0, "deg");
  s.choice("camera.distortion_model", &c.distortion, {DistortionModel::kNone, DistortionModel::kRadialTangential});
  s.custom(
      "camera.distortion_coefficients",
      [&c](const YAML::Node& node, const config::Location& at) {
        if (!node.IsSequence() || node.size() > 4) at.fail(node, "must be a list of 0 to 4 numbers");
        c.distortion_coeffs.clear();
        for (std::size_t i = 0; i < node.size(); ++i) c.distortion_coeffs.push_back(config::readReal(node[i], at, -2.0, 2.0));
      },
      [&c] {
        std::string text = "[";
        for (std::size_t i = 0; i < c.distortion_coeffs.size(); ++i) {
          text += (i ? ", " : "") + config::formatReal(c.distortion_coeffs[i]);
        }
        return text + "]";
      },
      "radtan: k1 k2 p1 p2");
  s.check([&c]() -> std::optional<config::FieldProblem> {
    if (c.distortion == DistortionModel::kNone) c.distortion_coeffs.clear();
    if (c.distortion == DistortionModel::kRadialTangential && c.distortion_coeffs.size() != 4) {
      return config::FieldProblem{"camera.distortion_coefficients", "radtan needs 4 coefficients k1 k2 p1 p2"};
    }
    return std::nullopt;
  });
  s.real("camera.rate_hz", &c.rate_hz, 0.1, 1000.0, "Hz");
  vector3(s, "camera.position_B", &c.position_B, -10.0, 10.0, "m");
  vector3(s, "camera.rpy_deg", &c.rpy_deg, -180.0, 180.0, "deg");
  s.custom(
      "camera.time_offset_ns",
      [&c](const YAML::Node& node, const config::Location& at) {
        c.time_offset_ns = config::readInteger(node, at, -1'000'000'000, 1'000'000'000);
      },
      [&c] { return std::to_string(c.time_offset_ns); }, "ns, t_imu = t_cam + offset");
  s.flag("camera.color", &c.color);
}

void declareImu(config::Schema& s, ImuOptions& imu) {
  s.real("imu.rate_hz", &imu.noise.rate_hz, 1.0, 10000.0, "Hz")
      .real("imu.gyroscope_noise_density", &imu.noise.gyro_noise_density, 0.0, 1.0, "rad/s/sqrt(Hz)")
      .real("imu.gyroscope_random_walk", &imu.noise.gyro_random_walk, 0.0, 1.0, "rad/s^2/sqrt(Hz)")
      .real("imu.accelerometer_noise_density", &imu.noise.accel_noise_density, 0.0, 10.0, "m/s^2/sqrt(Hz)")
      .real("imu.accelerometer_random_walk", &imu.noise.accel_random_walk, 0.0, 10.0, "m/s^3/sqrt(Hz)")
      .real("imu.gyro_bias_initial_std", &imu.gyro_bias_initial_std, 0.0, 1.0, "rad/s")
      .real("imu.accel_bias_initial_std", &imu.accel_bias_initial_std, 0.0, 10.0, "m/s^2")
      .flag("imu.add_noise", &imu.add_noise);
}

void declareRender(config::Schema& s, RenderOptions& r) {
  s.integer("render.supersampling", &r.supersampling, 1, 8, "samples per pixel side")
      .real("render.max_distance_m", &r.max_distance_m, 1.0, 1e5, "m");
  vector3(s, "render.light_dir_W", &r.light_dir_W, -1.0, 1.0, "");
  s.check([&r]() -> std::optional<config::FieldProblem> {
    if (r.light_dir_W.norm() < 1e-6) return config::FieldProblem{"render.light_dir_W", "must be non-zero"};
    return std::nullopt;
  });
  s.real("render.ambient", &r.ambient, 0.0, 1.0)
      .real("render.diffuse", &r.diffuse, 0.0, 1.0)
      .real("render.sky_horizon", &r.sky_horizon, 0.0, 1.0)
      .real("render.sky_zenith", &r.sky_zenith, 0.0, 1.0)
      .real("render.haze_distance_m", &r.haze_distance_m, 0.0, 1e5, "m")
      .real("render.exposure", &r.exposure, 0.05, 20.0)
      .real("render.exposure_variation", &r.exposure_variation, 0.0, 0.9)
      .real("render.exposure_period_s", &r.exposure_period_s, 0.1, 1e4, "s")
      .real("render.gamma", &r.gamma, 0.2, 5.0)
      .real("render.pixel_noise_std", &r.pixel_noise_std, 0.0, 50.0, "grey levels")
      // 0 = hardware concurrency; the pixels do not depend on it
      .integer("render.threads", &r.threads, 0, 256);
}

void declareCar(config::Schema& s, CarOptions& c) {
  s.real("car.speed_min_mps", &c.speed_min_mps, 0.5, 60.0, "m/s")
      .real("car.speed_max_mps", &c.speed_max_mps, 0.5, 60.0, "m/s")
      .real("car.accel_max_mps2", &c.accel_max_mps2, 0.1, 10.0, "m/s^2")
      .real("car.decel_max_mps2", &c.decel_max_mps2, 0.1, 10.0, "m/s^2")
      .real("car.lateral_accel_max_mps2", &c.lateral_accel_max_mps2, 0.1, 10.0, "m/s^2")
      .real("car.turn_radius_m", &c.turn_radius_m, 3.0, 50.0, "m")
      .real("car.stop_probability", &c.stop_probability, 0.0, 1.0)
      .real("car.stop_duration_min_s", &c.stop_duration_min_s, 0.0, 60.0, "s")
      .real("car.stop_duration_max_s", &c.stop_duration_max_s, 0.0, 120.0, "s")
      .real("car.pitch_per_accel", &c.pitch_per_accel, 0.0, 0.05, "rad per m/s^2")
      .real("car.roll_per_lateral_accel", &c.roll_per_lateral_accel, 0.0, 0.05, "rad per m/s^2")
      .real("car.road_roughness_rad", &c.road_roughness_rad, 0.0, 0.05, "rad")
      .real("car.imu_height_m", &c.imu_height_m, 0.2, 5.0, "m")
      .real("car.block_length_min_m", &c.block_length_min_m, 12.0, 2000.0, "m, >= 4 turn radii")
      .real("car.block_length_max_m", &c.block_length_max_m, 12.0, 5000.0, "m")
      .real("car.street_half_width_m", &c.street_half_width_m, 4.0, 40.0, "m")
      .real("car.building_height_min_m", &c.building_height_min_m, 2.0, 200.0, "m")
      .real("car.building_height_max_m", &c.building_height_max_m, 2.0, 300.0, "m")
      .real("car.knot_spacing_s", &c.knot_spacing_s, 0.01, 1.0, "s");
  ordered(s, "car.speed_min_mps", &c.speed_min_mps, "car.speed_max_mps", &c.speed_max_mps);
  ordered(s, "car.stop_duration_min_s", &c.stop_duration_min_s, "car.stop_duration_max_s", &c.stop_duration_max_s);
  s.check([&c]() -> std::optional<config::FieldProblem> {
    if (c.block_length_min_m >= 4.0 * c.turn_radius_m) return std::nullopt;
    return config::FieldProblem{"car.block_length_min_m", "must be >= 4 x car.turn_radius_m (" +
                                                              config::formatReal(4.0 * c.turn_radius_m) + ")"};
  });
  ordered(s, "car.block_length_min_m", &c.block_length_min_m, "car.block_length_max_m", &c.block_length_max_m);
  ordered(s, "car.building_height_min_m", &c.building_height_min_m, "car.building_height_max_m",
          &c.building_height_max_m);
}

void declareMav(config::Schema& s, MavOptions& m) {
  s.real("mav.speed_max_mps", &m.speed_max_mps, 0.1, 20.0, "m/s")
      .real("mav.angular_rate_max_radps", &m.angular_rate_max_radps, 0.1, 10.0, "rad/s")
      .real("mav.room_size_min_m", &m.room_size_min_m, 6.0, 100.0, "m")
      .real("mav.room_size_max_m", &m.room_size_max_m, 6.0, 200.0, "m")
      .real("mav.room_height_min_m", &m.room_height_min_m, 2.5, 30.0, "m")
      .real("mav.room_height_max_m", &m.room_height_max_m, 2.5, 50.0, "m")
      .real("mav.furniture_count", &m.furniture_count, 0.0, 500.0, "mean objects per room")
      .real("mav.clutter_count", &m.clutter_count, 0.0, 2000.0, "mean objects per room")
      .real("mav.knot_spacing_s", &m.knot_spacing_s, 0.01, 1.0, "s");
  ordered(s, "mav.room_size_min_m", &m.room_size_min_m, "mav.room_size_max_m", &m.room_size_max_m);
  ordered(s, "mav.room_height_min_m", &m.room_height_min_m, "mav.room_height_max_m", &m.room_height_max_m);
}

void declareHandheld(config::Schema& s, HandheldOptions& h) {
  s.real("handheld.speed_min_mps", &h.speed_min_mps, 0.2, 5.0, "m/s")
      .real("handheld.speed_max_mps", &h.speed_max_mps, 0.2, 5.0, "m/s")
      .real("handheld.step_length_m", &h.step_length_m, 0.2, 2.0, "m")
      .real("handheld.bob_amplitude_m", &h.bob_amplitude_m, 0.0, 0.2, "m")
      .real("handheld.sway_amplitude_m", &h.sway_amplitude_m, 0.0, 0.2, "m")
      .real("handheld.rotation_sway_deg", &h.rotation_sway_deg, 0.0, 20.0, "deg")
      .real("handheld.look_around_deg", &h.look_around_deg, 0.0, 45.0, "deg")
      .real("handheld.camera_height_m", &h.camera_height_m, 0.3, 3.0, "m")
      .real("handheld.turn_radius_m", &h.turn_radius_m, 0.3, 10.0, "m")
      .real("handheld.leg_length_min_m", &h.leg_length_min_m, 1.2, 500.0, "m, >= 4 turn radii")
      .real("handheld.leg_length_max_m", &h.leg_length_max_m, 1.2, 1000.0, "m")
      .real("handheld.corridor_probability", &h.corridor_probability, 0.0, 1.0)
      .real("handheld.corridor_width_m", &h.corridor_width_m, 1.5, 10.0, "m")
      .real("handheld.knot_spacing_s", &h.knot_spacing_s, 0.01, 1.0, "s");
  ordered(s, "handheld.speed_min_mps", &h.speed_min_mps, "handheld.speed_max_mps", &h.speed_max_mps);
  s.check([&h]() -> std::optional<config::FieldProblem> {
    if (h.leg_length_min_m >= 4.0 * h.turn_radius_m) return std::nullopt;
    return config::FieldProblem{"handheld.leg_length_min_m", "must be >= 4 x handheld.turn_radius_m (" +
                                                                 config::formatReal(4.0 * h.turn_radius_m) + ")"};
  });
  ordered(s, "handheld.leg_length_min_m", &h.leg_length_min_m, "handheld.leg_length_max_m", &h.leg_length_max_m);
}

// Every setting of a simulation file.
config::Schema schema(SimulationConfig& c) {
  config::Schema s;
  s.choice("profile", &c.profile, {MotionProfile::kCar, MotionProfile::kMav, MotionProfile::kHandheld})
      .unsignedInteger("seed", &c.seed)
      .real("duration_s", &c.duration_s, 0.5, 1e5, "s")
      .real("still_start_s", &c.still_start_s, 0.0, 1e4, "s")
      .seconds("start_time_s", &c.start_time_ns, 0.0, 9e9);
  declareCamera(s, c.camera);
  declareImu(s, c.imu);
  declareRender(s, c.render);
  declareCar(s, c.car);
  declareMav(s, c.mav);
  declareHandheld(s, c.handheld);
  return s;
}

}  // namespace

std::optional<MotionProfile> motionProfileFromString(const std::string& name) {
  if (name == "car") return MotionProfile::kCar;
  if (name == "mav") return MotionProfile::kMav;
  if (name == "handheld") return MotionProfile::kHandheld;
  return std::nullopt;
}

std::string toString(MotionProfile profile) {
  switch (profile) {
    case MotionProfile::kCar: return "car";
    case MotionProfile::kMav: return "mav";
    case MotionProfile::kHandheld: return "handheld";
  }
  return "unknown";
}

SimulationConfig defaultSimulationConfig(MotionProfile profile) {
  SimulationConfig c;
  c.profile = profile;
  switch (profile) {
    case MotionProfile::kCar:
      c.duration_s = 60.0;
      c.imu.noise.rate_hz = 100.0;
      c.camera.rate_hz = 10.0;
      c.camera.horizontal_fov_deg = 80.0;
      c.camera.position_B = Eigen::Vector3d(0.3, 0.0, 0.65);
      c.render.haze_distance_m = 300.0;
      c.render.max_distance_m = 500.0;
      break;
    case MotionProfile::kMav:
      c.imu.noise.rate_hz = 200.0;
      c.camera.rate_hz = 20.0;
      c.camera.horizontal_fov_deg = 90.0;
      c.camera.position_B = Eigen::Vector3d(0.05, -0.02, 0.0);
      c.render.light_dir_W = Eigen::Vector3d(0.3, 0.5, 0.8);
      c.render.ambient = 0.55;
      c.render.diffuse = 0.45;
      c.render.max_distance_m = 100.0;
      break;
    case MotionProfile::kHandheld:
      c.duration_s = 60.0;
      c.imu.noise.rate_hz = 100.0;
      c.camera.rate_hz = 10.0;
      c.camera.horizontal_fov_deg = 85.0;
      c.camera.position_B = Eigen::Vector3d(0.02, 0.0, 0.01);
      c.render.haze_distance_m = 200.0;
      c.render.max_distance_m = 300.0;
      break;
  }
  return c;
}

SimulationConfig parseSimulationConfig(const std::string& text, const std::string& file_label) {
  const YAML::Node root = config::loadText(text, file_label);
  if (!root.IsMap()) throw InputError(file_label, config::lineOf(root), "", "expected a mapping of settings");
  // The profile picks the defaults every other key overrides, so it is read first.
  const YAML::Node profile_node = root["profile"];
  const config::Location at{file_label, "profile"};
  if (!profile_node.IsDefined()) at.fail(root, "required: car, mav or handheld");
  const std::optional<MotionProfile> profile = motionProfileFromString(config::readText(profile_node, at));
  if (!profile) at.fail(profile_node, "'" + profile_node.Scalar() + "' is not one of: car, mav, handheld");
  SimulationConfig c = defaultSimulationConfig(*profile);
  schema(c).read(root, file_label);
  c.render.seed = c.seed;
  return c;
}

std::string toYaml(const SimulationConfig& config) {
  SimulationConfig copy = config;  // the schema binds mutable pointers; printing reads only
  return schema(copy).print();
}

SimulationConfig loadSimulationConfig(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), 0, "", "cannot open file");
  std::stringstream text;
  text << in.rdbuf();
  return parseSimulationConfig(text.str(), path.string());
}

CameraIntrinsics cameraIntrinsics(const CameraOptions& camera) {
  CameraIntrinsics k;
  k.width = camera.width;
  k.height = camera.height;
  k.fx = k.fy = 0.5 * camera.width / std::tan(0.5 * camera.horizontal_fov_deg * kDegToRad);
  k.cx = 0.5 * (camera.width - 1);
  k.cy = 0.5 * (camera.height - 1);
  k.distortion = camera.distortion;
  k.coeffs = camera.distortion_coeffs;
  return k;
}

SE3 cameraExtrinsic(const CameraOptions& camera) {
  Eigen::Matrix3d R_forward;
  R_forward << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  const Eigen::Vector3d rpy = camera.rpy_deg * kDegToRad;
  const Eigen::Matrix3d R_tilt = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                                  Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                                     .toRotationMatrix();
  return SE3(R_tilt * R_forward, camera.position_B);
}

}  // namespace ssf::simulator
