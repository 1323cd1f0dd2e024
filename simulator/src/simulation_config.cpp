#include "ssf/simulator/simulation_config.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "ssf/estimator/input_error.h"
#include "ssf/estimator/so3.h"

namespace ssf::simulator {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

/// One YAML mapping: typed reads with range checks, and a final check that every key
/// present was known. Errors name the file, the 1-based line and the dotted key path.
class Section {
 public:
  Section(YAML::Node node, std::string prefix, const std::string& file)
      : node_(std::move(node)), prefix_(std::move(prefix)), file_(file) {
    if (node_ && !node_.IsNull() && !node_.IsMap()) fail(node_, "", "must be a mapping");
  }

  void read(const std::string& key, double* field, double lo, double hi) {
    const YAML::Node v = take(key);
    if (!v) return;
    double value = 0.0;
    try {
      value = v.as<double>();
    } catch (const YAML::Exception&) {
      fail(v, key, "must be a number");
    }
    if (!std::isfinite(value) || value < lo || value > hi) {
      std::ostringstream msg;
      msg << "must be in [" << lo << ", " << hi << "], got " << v.Scalar();
      fail(v, key, msg.str());
    }
    *field = value;
  }

  void read(const std::string& key, int* field, int lo, int hi) {
    double value = *field;
    read(key, &value, lo, hi);
    if (value != std::floor(value)) failKey(key, "must be an integer");
    *field = static_cast<int>(value);
  }

  void read(const std::string& key, std::int64_t* field, std::int64_t lo, std::int64_t hi) {
    double value = static_cast<double>(*field);  // exact: the bounds are far below 2^53
    read(key, &value, static_cast<double>(lo), static_cast<double>(hi));
    if (value != std::floor(value)) failKey(key, "must be an integer");
    *field = static_cast<std::int64_t>(value);
  }

  void read(const std::string& key, bool* field) {
    const YAML::Node v = take(key);
    if (!v) return;
    try {
      *field = v.as<bool>();
    } catch (const YAML::Exception&) {
      fail(v, key, "must be true or false");
    }
  }

  void read(const std::string& key, std::uint64_t* field) {
    const YAML::Node v = take(key);
    if (!v) return;
    try {
      *field = v.as<std::uint64_t>();
    } catch (const YAML::Exception&) {
      fail(v, key, "must be a non-negative integer");
    }
  }

  void read(const std::string& key, std::string* field) {
    const YAML::Node v = take(key);
    if (!v) return;
    if (!v.IsScalar()) fail(v, key, "must be a string");
    *field = v.Scalar();
  }

  void readList(const std::string& key, std::vector<double>* field, std::size_t min_size, std::size_t max_size,
                double lo, double hi) {
    const YAML::Node v = take(key);
    if (!v) return;
    if (!v.IsSequence() || v.size() < min_size || v.size() > max_size) {
      std::ostringstream msg;
      msg << "must be a list of " << min_size << (min_size == max_size ? "" : " to " + std::to_string(max_size))
          << " numbers";
      fail(v, key, msg.str());
    }
    field->clear();
    for (std::size_t i = 0; i < v.size(); ++i) {
      double value = 0.0;
      try {
        value = v[i].as<double>();
      } catch (const YAML::Exception&) {
        fail(v[i], key, "must contain numbers only");
      }
      if (!std::isfinite(value) || value < lo || value > hi) {
        std::ostringstream msg;
        msg << "entries must be in [" << lo << ", " << hi << "]";
        fail(v[i], key, msg.str());
      }
      field->push_back(value);
    }
  }

  void read(const std::string& key, Eigen::Vector3d* field, double lo, double hi) {
    std::vector<double> values;
    readList(key, &values, 3, 3, lo, hi);
    if (!values.empty()) *field = Eigen::Vector3d(values[0], values[1], values[2]);
  }

  Section section(const std::string& key) {
    const YAML::Node v = take(key);
    return Section(v ? v : YAML::Node(YAML::NodeType::Null), prefix_ + key + ".", file_);
  }

  /// Throws on a key that no read() asked for (a typo must not be ignored silently).
  void finish() const {
    if (!node_ || !node_.IsMap()) return;
    for (const auto& entry : node_) {
      const std::string key = entry.first.as<std::string>();
      if (!known_.count(key)) fail(entry.first, key, "unknown key");
    }
  }

  /// Fails at the key's value when present, else at the section.
  [[noreturn]] void failKey(const std::string& key, const std::string& problem) const {
    if (node_ && node_.IsMap() && node_[key]) fail(node_[key], key, problem);
    fail(node_, key, problem);
  }

  [[noreturn]] void fail(const YAML::Node& at, const std::string& key, const std::string& problem) const {
    const auto mark = at.Mark();
    throw InputError(file_, mark.line >= 0 ? mark.line + 1 : 0, prefix_ + key, problem);
  }

 private:
  /// The key's value, or an invalid node (false in a boolean test) when absent or null.
  YAML::Node take(const std::string& key) {
    known_.insert(key);
    if (!node_ || !node_.IsMap()) return absent();
    YAML::Node v = node_[key];
    if (!v || v.IsNull()) return absent();
    return v;
  }
  /// yaml-cpp's "zombie" node: operator! is true for it, unlike a default (null) node.
  static YAML::Node absent() {
    static const YAML::Node empty_map(YAML::NodeType::Map);
    return empty_map["absent"];
  }

  YAML::Node node_;
  std::string prefix_;
  const std::string& file_;
  std::set<std::string> known_;
};

void readCamera(Section s, CameraOptions* c) {
  s.read("width", &c->width, 16, 8192);
  s.read("height", &c->height, 16, 8192);
  s.read("horizontal_fov_deg", &c->horizontal_fov_deg, 20.0, 150.0);
  std::string model = toString(c->distortion);
  s.read("distortion_model", &model);
  const auto parsed = distortionModelFromString(model);
  if (!parsed || *parsed == DistortionModel::kEquidistant) {
    s.failKey("distortion_model", "must be none or radtan, got '" + model + "'");
  }
  c->distortion = *parsed;
  s.readList("distortion_coefficients", &c->distortion_coeffs, 0, 4, -2.0, 2.0);
  if (c->distortion == DistortionModel::kNone) c->distortion_coeffs.clear();
  if (c->distortion == DistortionModel::kRadialTangential && c->distortion_coeffs.size() != 4) {
    s.failKey("distortion_coefficients", "radtan needs 4 coefficients k1 k2 p1 p2");
  }
  s.read("rate_hz", &c->rate_hz, 0.1, 1000.0);
  s.read("position_B", &c->position_B, -10.0, 10.0);
  s.read("rpy_deg", &c->rpy_deg, -180.0, 180.0);
  s.read("time_offset_ns", &c->time_offset_ns, std::int64_t{-1'000'000'000}, std::int64_t{1'000'000'000});
  s.read("color", &c->color);
  s.finish();
}

void readImu(Section s, ImuOptions* imu) {
  s.read("rate_hz", &imu->noise.rate_hz, 1.0, 10000.0);
  s.read("gyroscope_noise_density", &imu->noise.gyro_noise_density, 0.0, 1.0);
  s.read("gyroscope_random_walk", &imu->noise.gyro_random_walk, 0.0, 1.0);
  s.read("accelerometer_noise_density", &imu->noise.accel_noise_density, 0.0, 10.0);
  s.read("accelerometer_random_walk", &imu->noise.accel_random_walk, 0.0, 10.0);
  s.read("gyro_bias_initial_std", &imu->gyro_bias_initial_std, 0.0, 1.0);
  s.read("accel_bias_initial_std", &imu->accel_bias_initial_std, 0.0, 10.0);
  s.read("add_noise", &imu->add_noise);
  s.finish();
}

void readRender(Section s, RenderOptions* r) {
  s.read("supersampling", &r->supersampling, 1, 8);
  s.read("max_distance_m", &r->max_distance_m, 1.0, 1e5);
  s.read("light_dir_W", &r->light_dir_W, -1.0, 1.0);
  if (r->light_dir_W.norm() < 1e-6) s.failKey("light_dir_W", "must be non-zero");
  s.read("ambient", &r->ambient, 0.0, 1.0);
  s.read("diffuse", &r->diffuse, 0.0, 1.0);
  s.read("sky_horizon", &r->sky_horizon, 0.0, 1.0);
  s.read("sky_zenith", &r->sky_zenith, 0.0, 1.0);
  s.read("haze_distance_m", &r->haze_distance_m, 0.0, 1e5);
  s.read("exposure", &r->exposure, 0.05, 20.0);
  s.read("exposure_variation", &r->exposure_variation, 0.0, 0.9);
  s.read("exposure_period_s", &r->exposure_period_s, 0.1, 1e4);
  s.read("gamma", &r->gamma, 0.2, 5.0);
  s.read("pixel_noise_std", &r->pixel_noise_std, 0.0, 50.0);
  s.read("threads", &r->threads, 0, 256);  // 0 = hardware concurrency; pixels do not depend on it
  s.finish();
}

void readCar(Section s, CarOptions* c) {
  s.read("speed_min_mps", &c->speed_min_mps, 0.5, 60.0);
  s.read("speed_max_mps", &c->speed_max_mps, c->speed_min_mps, 60.0);
  s.read("accel_max_mps2", &c->accel_max_mps2, 0.1, 10.0);
  s.read("decel_max_mps2", &c->decel_max_mps2, 0.1, 10.0);
  s.read("lateral_accel_max_mps2", &c->lateral_accel_max_mps2, 0.1, 10.0);
  s.read("turn_radius_m", &c->turn_radius_m, 3.0, 50.0);
  s.read("stop_probability", &c->stop_probability, 0.0, 1.0);
  s.read("stop_duration_min_s", &c->stop_duration_min_s, 0.0, 60.0);
  s.read("stop_duration_max_s", &c->stop_duration_max_s, c->stop_duration_min_s, 120.0);
  s.read("pitch_per_accel", &c->pitch_per_accel, 0.0, 0.05);
  s.read("roll_per_lateral_accel", &c->roll_per_lateral_accel, 0.0, 0.05);
  s.read("road_roughness_rad", &c->road_roughness_rad, 0.0, 0.05);
  s.read("imu_height_m", &c->imu_height_m, 0.2, 5.0);
  s.read("block_length_min_m", &c->block_length_min_m, 4.0 * c->turn_radius_m, 2000.0);
  s.read("block_length_max_m", &c->block_length_max_m, c->block_length_min_m, 5000.0);
  s.read("street_half_width_m", &c->street_half_width_m, 4.0, 40.0);
  s.read("building_height_min_m", &c->building_height_min_m, 2.0, 200.0);
  s.read("building_height_max_m", &c->building_height_max_m, c->building_height_min_m, 300.0);
  s.read("knot_spacing_s", &c->knot_spacing_s, 0.01, 1.0);
  s.finish();
}

void readMav(Section s, MavOptions* m) {
  s.read("speed_max_mps", &m->speed_max_mps, 0.1, 20.0);
  s.read("angular_rate_max_radps", &m->angular_rate_max_radps, 0.1, 10.0);
  s.read("room_size_min_m", &m->room_size_min_m, 6.0, 100.0);
  s.read("room_size_max_m", &m->room_size_max_m, m->room_size_min_m, 200.0);
  s.read("room_height_min_m", &m->room_height_min_m, 2.5, 30.0);
  s.read("room_height_max_m", &m->room_height_max_m, m->room_height_min_m, 50.0);
  s.read("furniture_count", &m->furniture_count, 0.0, 500.0);
  s.read("clutter_count", &m->clutter_count, 0.0, 2000.0);
  s.read("knot_spacing_s", &m->knot_spacing_s, 0.01, 1.0);
  s.finish();
}

void readHandheld(Section s, HandheldOptions* h) {
  s.read("speed_min_mps", &h->speed_min_mps, 0.2, 5.0);
  s.read("speed_max_mps", &h->speed_max_mps, h->speed_min_mps, 5.0);
  s.read("step_length_m", &h->step_length_m, 0.2, 2.0);
  s.read("bob_amplitude_m", &h->bob_amplitude_m, 0.0, 0.2);
  s.read("sway_amplitude_m", &h->sway_amplitude_m, 0.0, 0.2);
  s.read("rotation_sway_deg", &h->rotation_sway_deg, 0.0, 20.0);
  s.read("look_around_deg", &h->look_around_deg, 0.0, 45.0);
  s.read("camera_height_m", &h->camera_height_m, 0.3, 3.0);
  s.read("turn_radius_m", &h->turn_radius_m, 0.3, 10.0);
  s.read("leg_length_min_m", &h->leg_length_min_m, 4.0 * h->turn_radius_m, 500.0);
  s.read("leg_length_max_m", &h->leg_length_max_m, h->leg_length_min_m, 1000.0);
  s.read("corridor_probability", &h->corridor_probability, 0.0, 1.0);
  s.read("corridor_width_m", &h->corridor_width_m, 1.5, 10.0);
  s.read("knot_spacing_s", &h->knot_spacing_s, 0.01, 1.0);
  s.finish();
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
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(file_label, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", "not valid YAML: " + e.msg);
  }
  Section top(root, "", file_label);
  std::string profile_name;
  top.read("profile", &profile_name);
  const auto profile = motionProfileFromString(profile_name);
  if (!profile) top.failKey("profile", "must be car, mav or handheld");
  SimulationConfig c = defaultSimulationConfig(*profile);
  top.read("seed", &c.seed);
  top.read("duration_s", &c.duration_s, 0.5, 1e5);
  top.read("still_start_s", &c.still_start_s, 0.0, 1e4);
  double start_s = nsToSeconds(c.start_time_ns);
  top.read("start_time_s", &start_s, 0.0, 9e9);
  c.start_time_ns = secondsToNs(start_s);
  readCamera(top.section("camera"), &c.camera);
  readImu(top.section("imu"), &c.imu);
  readRender(top.section("render"), &c.render);
  readCar(top.section("car"), &c.car);
  readMav(top.section("mav"), &c.mav);
  readHandheld(top.section("handheld"), &c.handheld);
  top.finish();
  c.render.seed = c.seed;
  return c;
}

SimulationConfig loadSimulationConfig(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), 0, "", "cannot open the file");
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
