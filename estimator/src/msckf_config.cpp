// The one place the MSCKF's YAML settings are parsed and printed.
#include "ssf/estimator/msckf_config.h"

#include <sstream>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "ssf/estimator/input_error.h"

namespace ssf {
namespace {

// One setting bound to an instance; parser and printer walk the same list.
struct Field {
  std::string key;  ///< "section.key" or "key"
  int* integer = nullptr;
  double* real = nullptr;
  bool* flag = nullptr;
  double min = 0.0;  ///< inclusive lower bound of numbers
  InitializationMode* mode = nullptr;
};

std::vector<Field> fields(MsckfEstimatorOptions& o) {
  MsckfOptions& f = o.filter;
  auto i = [](const char* k, int* p, double min) { return Field{k, p, nullptr, nullptr, min, nullptr}; };
  auto d = [](const char* k, double* p, double min) { return Field{k, nullptr, p, nullptr, min, nullptr}; };
  auto b = [](const char* k, bool* p) { return Field{k, nullptr, nullptr, p, 0.0, nullptr}; };
  Field start{"initialization", nullptr, nullptr, nullptr, 0.0, &o.initialization};
  return {
      start,
      i("max_clones", &f.max_clones, 2),
      i("max_features_per_update", &f.max_features_per_update, 1),
      i("min_track_length", &f.min_track_length, 2),
      d("pixel_noise_px", &f.pixel_noise_px, 1e-6),
      b("chi2_gating", &f.chi2_gating),
      d("chi2_confidence", &f.chi2_confidence, 0.5),
      d("chi2_multiplier", &f.chi2_multiplier, 1e-6),
      b("first_estimate_jacobians", &f.first_estimate_jacobians),
      b("estimate_extrinsic", &f.estimate_extrinsic),
      b("estimate_time_offset", &f.estimate_time_offset),
      d("triangulation.min_depth_m", &f.triangulation.min_depth_m, 0.0),
      d("triangulation.max_depth_m", &f.triangulation.max_depth_m, 1e-3),
      d("triangulation.max_condition", &f.triangulation.max_condition, 1.0),
      d("triangulation.max_rms_residual", &f.triangulation.max_rms_residual, 1e-9),
      d("initial_std.attitude_rad", &f.initial_std.attitude_rad, 1e-9),
      d("initial_std.yaw_rad", &f.initial_std.yaw_rad, 1e-9),
      d("initial_std.position_m", &f.initial_std.position_m, 1e-9),
      d("initial_std.velocity_mps", &f.initial_std.velocity_mps, 1e-9),
      d("initial_std.gyro_bias_radps", &f.initial_std.gyro_bias_radps, 1e-9),
      d("initial_std.accel_bias_mps2", &f.initial_std.accel_bias_mps2, 1e-9),
      d("relative_pose.variance_scale", &f.relative_pose.variance_scale, 1e-9),
      d("relative_pose.missing_input_variance_scale", &f.relative_pose.missing_input_variance_scale, 1.0),
      b("relative_pose.chi2_gating", &f.relative_pose.chi2_gating),
      d("relative_pose.chi2_multiplier", &f.relative_pose.chi2_multiplier, 1e-6),
      b("consistency.enabled", &f.consistency.enabled),
      d("consistency.window_s", &f.consistency.window_s, 0.1),
      i("consistency.min_dof", &f.consistency.min_dof, 1),
      d("consistency.nis_false_alarm", &f.consistency.nis_false_alarm, 1e-15),
      d("consistency.max_nis_ratio", &f.consistency.max_nis_ratio, 0.0),
      i("consistency.min_reference_frames", &f.consistency.min_reference_frames, 1),
      d("consistency.max_rejected_share", &f.consistency.max_rejected_share, 0.0),
      i("consistency.min_gated", &f.consistency.min_gated, 1),
      d("consistency.reinit_velocity_std_mps", &f.consistency.reinit_velocity_std_mps, 0.0),
      b("zero_velocity.enabled", &f.zero_velocity.enabled),
      d("zero_velocity.imu_noise_multiplier", &f.zero_velocity.imu_noise_multiplier, 1e-6),
      d("zero_velocity.chi2_confidence", &f.zero_velocity.chi2_confidence, 0.5),
      d("zero_velocity.chi2_multiplier", &f.zero_velocity.chi2_multiplier, 0.0),
      i("zero_velocity.min_imu_samples", &f.zero_velocity.min_imu_samples, 1),
      d("zero_velocity.max_disparity_px", &f.zero_velocity.max_disparity_px, 0.0),
      i("zero_velocity.min_common_features", &f.zero_velocity.min_common_features, 1),
      d("zero_velocity.max_speed_mps", &f.zero_velocity.max_speed_mps, 0.0),
      b("zero_velocity.update_gyro_bias", &f.zero_velocity.update_gyro_bias),
      d("zero_velocity.velocity_noise_multiplier", &f.zero_velocity.velocity_noise_multiplier, 1e-6),
      b("zero_velocity.only_at_start", &f.zero_velocity.only_at_start),
      b("zero_velocity.disparity_from_last_frame", &f.zero_velocity.disparity_from_last_frame),
      d("static_init.window_s", &o.static_init.window_s, 0.05),
      d("static_init.max_accel_std", &o.static_init.max_accel_std, 0.0),
      d("static_init.max_gyro_std", &o.static_init.max_gyro_std, 0.0),
      d("static_init.gravity_tolerance", &o.static_init.gravity_tolerance, 0.0),
      d("dynamic_init.window_s", &o.dynamic_init.window_s, 0.1),
      i("dynamic_init.min_frames", &o.dynamic_init.min_frames, 3),
      i("dynamic_init.min_features", &o.dynamic_init.min_features, 1),
      i("dynamic_init.min_observations", &o.dynamic_init.min_observations, 2),
      d("dynamic_init.min_parallax_deg", &o.dynamic_init.min_parallax_deg, 0.0),
      d("dynamic_init.max_gravity_error", &o.dynamic_init.max_gravity_error, 1e-6),
      d("dynamic_init.max_reprojection_rms_px", &o.dynamic_init.max_reprojection_rms_px, 1e-6),
      d("dynamic_init.pixel_std_px", &o.dynamic_init.pixel_std_px, 1e-6),
      d("dynamic_init.attitude_std_rad", &o.dynamic_init.attitude_std_rad, 1e-9),
      d("dynamic_init.velocity_std_mps", &o.dynamic_init.velocity_std_mps, 1e-9),
  };
}

[[noreturn]] void fail(const std::string& path, const YAML::Node& node, const std::string& key, const std::string& problem) {
  throw InputError(path, node.Mark().line >= 0 ? node.Mark().line + 1 : 0, "msckf." + key, problem);
}

void setField(const std::string& path, const Field& field, const YAML::Node& value) {
  if (!value.IsScalar()) fail(path, value, field.key, "expected a scalar");
  if (field.mode) {
    const std::optional<InitializationMode> mode = parseInitializationMode(value.as<std::string>());
    if (!mode) fail(path, value, field.key, "expected static, dynamic or auto");
    *field.mode = *mode;
    return;
  }
  try {
    if (field.flag) {
      *field.flag = value.as<bool>();
      return;
    }
    const double v = field.integer ? static_cast<double>(value.as<int>()) : value.as<double>();
    if (!(v >= field.min)) fail(path, value, field.key, "expected a number >= " + std::to_string(field.min));
    if (field.integer) *field.integer = static_cast<int>(v);
    if (field.real) *field.real = v;
  } catch (const YAML::BadConversion&) {
    fail(path, value, field.key, field.flag ? "expected true or false" : "expected a number");
  }
}

}  // namespace

MsckfEstimatorOptions msckfOptionsFor(const RigCalibration& rig) {
  MsckfEstimatorOptions msckf;
  msckf.filter.imu_noise = rig.imu.noise;
  msckf.filter.T_B_C = rig.camera.T_B_C;
  msckf.filter.time_offset_ns = rig.camera.time_offset_ns;
  msckf.filter.focal_length_px = 0.5 * (rig.camera.intrinsics.fx + rig.camera.intrinsics.fy);
  return msckf;
}

void applyMsckfConfig(const std::string& path, MsckfEstimatorOptions& options) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw InputError(path, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", e.msg);
  }
  const YAML::Node section = root.IsMap() ? root["msckf"] : YAML::Node();
  if (!section.IsDefined() || section.IsNull()) return;
  if (!section.IsMap()) fail(path, section, "", "expected a mapping of MSCKF settings");
  const std::vector<Field> known = fields(options);
  auto find = [&](const std::string& key) -> const Field* {
    for (const Field& f : known) {
      if (f.key == key) return &f;
    }
    return nullptr;
  };
  for (const auto& entry : section) {
    const std::string key = entry.first.as<std::string>();
    if (entry.second.IsMap()) {
      for (const auto& sub : entry.second) {
        const std::string full = key + "." + sub.first.as<std::string>();
        const Field* f = find(full);
        if (!f) fail(path, sub.first, full, "unknown key");
        setField(path, *f, sub.second);
      }
    } else {
      const Field* f = find(key);
      if (!f) fail(path, entry.first, key, "unknown key");
      setField(path, *f, entry.second);
    }
  }
}

std::string msckfConfigYaml(const MsckfEstimatorOptions& options) {
  MsckfEstimatorOptions copy = options;
  std::ostringstream out;
  out << "msckf:\n";
  std::string section;
  for (const Field& f : fields(copy)) {
    const auto dot = f.key.find('.');
    std::string name = f.key;
    if (dot != std::string::npos) {
      const std::string s = f.key.substr(0, dot);
      if (s != section) out << "  " << s << ":\n";
      section = s;
      name = "  " + f.key.substr(dot + 1);
    }
    out << "  " << name << ": ";
    if (f.flag) out << (*f.flag ? "true" : "false");
    if (f.integer) out << *f.integer;
    if (f.real) out << *f.real;
    if (f.mode) out << toString(*f.mode);
    out << "\n";
  }
  return out.str();
}

}  // namespace ssf
