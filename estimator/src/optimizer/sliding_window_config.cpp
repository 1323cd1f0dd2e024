// The one place the sliding-window YAML is parsed and printed.
#include "ssf/estimator/optimizer/sliding_window_config.h"

#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "ssf/estimator/input_error.h"

namespace ssf::optimizer {
namespace {

// One option bound to an instance by its dotted YAML key; exactly one binding is set.
// Parser and printer walk the same list, so a key is spelled once.
struct Field {
  std::string key;
  int* integer = nullptr;
  double* real = nullptr;
  bool* flag = nullptr;
  std::function<bool(const std::string&)> parse_choice;   ///< enum: false for an unknown word
  std::function<std::string()> print_choice;
  std::string choices;                                    ///< "a | b" for errors
};

template <typename Enum>
Field choiceField(std::string key, Enum* value, std::vector<Enum> all) {
  Field f;
  f.key = std::move(key);
  for (Enum e : all) f.choices += (f.choices.empty() ? "" : " | ") + toString(e);
  f.parse_choice = [value, all](const std::string& word) {
    for (Enum e : all) {
      if (toString(e) == word) {
        *value = e;
        return true;
      }
    }
    return false;
  };
  f.print_choice = [value] { return toString(*value); };
  return f;
}

std::vector<Field> fields(SlidingWindowOptions& o) {
  auto i = [](std::string key, int* p) { Field f; f.key = std::move(key); f.integer = p; return f; };
  auto d = [](std::string key, double* p) { Field f; f.key = std::move(key); f.real = p; return f; };
  auto b = [](std::string key, bool* p) { Field f; f.key = std::move(key); f.flag = p; return f; };
  const std::vector<RobustLossKind> losses = {RobustLossKind::kNone, RobustLossKind::kHuber, RobustLossKind::kCauchy};
  return {
      choiceField("mode", &o.mode, {SlidingWindowMode::kHybrid, SlidingWindowMode::kClassical, SlidingWindowMode::kFull}),
      i("window_size", &o.window_size),
      d("max_imu_gap_s", &o.max_imu_gap_s),
      d("imu_gap_information_scale", &o.imu_gap_information_scale),
      d("imu_gated_information_scale", &o.imu_gated_information_scale),
      d("imu_hole.angular_acceleration_density", &o.imu_hole.angular_acceleration_density),
      d("imu_hole.jerk_density", &o.imu_hole.jerk_density),
      d("imu_gate_ratio", &o.imu_gate_ratio),
      d("imu_gate_confidence", &o.imu_gate_confidence),
      d("marginalization_eigenvalue_epsilon", &o.marginalization_eigenvalue_epsilon),
      choiceField("solver.linear_solver", &o.solver.linear_solver,
                  {LinearSolverKind::kDenseSchur, LinearSolverKind::kSparseSchur, LinearSolverKind::kDenseQr,
                   LinearSolverKind::kSparseNormalCholesky}),
      i("solver.max_iterations", &o.solver.max_iterations),
      d("solver.max_solver_time_s", &o.solver.max_solver_time_s),
      i("solver.num_threads", &o.solver.num_threads),
      b("learned.use_predicted_variance", &o.learned.use_predicted_variance),
      d("learned.configured_translation_variance", &o.learned.configured_translation_variance),
      d("learned.configured_rotation_variance", &o.learned.configured_rotation_variance),
      d("learned.min_translation_variance", &o.learned.min_translation_variance),
      d("learned.translation_correlation_frames", &o.learned.translation_correlation_frames),
      d("learned.translation_bias_correlation_frames", &o.learned.translation_bias_correlation_frames),
      d("learned.translation_bias_fraction", &o.learned.translation_bias_fraction),
      d("learned.translation_bias_max_std_m", &o.learned.translation_bias_max_std_m),
      i("learned.translation_bias_whiteness_frames", &o.learned.translation_bias_whiteness_frames),
      i("learned.translation_bias_whiteness_min_samples", &o.learned.translation_bias_whiteness_min_samples),
      d("learned.min_rotation_variance", &o.learned.min_rotation_variance),
      d("learned.image_missing_variance_scale", &o.learned.image_missing_variance_scale),
      d("learned.imu_missing_variance_scale", &o.learned.imu_missing_variance_scale),
      choiceField("learned.gate", &o.learned.gate, {LearnedResidualOptions::Gate::kNone, LearnedResidualOptions::Gate::kVisual}),
      d("learned.gate_min_weight", &o.learned.gate_min_weight),
      d("learned.gate_exponent", &o.learned.gate_exponent),
      choiceField("learned.loss", &o.learned.loss.kind, losses),
      d("learned.loss_scale", &o.learned.loss.scale),
      i("learned.rotation_consistency_frames", &o.learned.rotation_consistency_frames),
      i("learned.rotation_consistency_min_samples", &o.learned.rotation_consistency_min_samples),
      d("learned.gyro_measured_rotation_variance", &o.learned.gyro_measured_rotation_variance),
      d("learned.outlier_confidence", &o.learned.outlier_confidence),
      d("learned.outlier_velocity_std_mps", &o.learned.outlier_velocity_std_mps),
      i("learned.outlier_max_consecutive", &o.learned.outlier_max_consecutive),
      d("visual.pixel_noise_px", &o.visual.pixel_noise_px),
      i("visual.min_track_length", &o.visual.min_track_length),
      i("visual.max_features", &o.visual.max_features),
      d("visual.outlier_threshold_px", &o.visual.outlier_threshold_px),
      b("visual.marginalize_features", &o.visual.marginalize_features),
      b("visual.chi2_gating", &o.visual.chi2_gating),
      d("visual.chi2_confidence", &o.visual.chi2_confidence),
      d("visual.frame_outlier_fraction", &o.visual.frame_outlier_fraction),
      i("visual.frame_min_tracks", &o.visual.frame_min_tracks),
      d("visual.min_depth_m", &o.visual.triangulation.min_depth_m),
      d("visual.max_depth_m", &o.visual.triangulation.max_depth_m),
      choiceField("visual.loss", &o.visual.loss.kind, losses),
      d("visual.loss_scale", &o.visual.loss.scale),
      d("initial_std.attitude_rad", &o.initial_std.attitude_rad),
      d("initial_std.position_m", &o.initial_std.position_m),
      d("initial_std.velocity_mps", &o.initial_std.velocity_mps),
      d("initial_std.gyro_bias_radps", &o.initial_std.gyro_bias_radps),
      d("initial_std.accel_bias_mps2", &o.initial_std.accel_bias_mps2),
      d("initial_std.static_velocity_mps", &o.initial_std.static_velocity_mps),
      d("failure.max_speed_mps", &o.failure.max_speed_mps),
      d("failure.max_gyro_bias_radps", &o.failure.max_gyro_bias_radps),
      d("failure.max_accel_bias_mps2", &o.failure.max_accel_bias_mps2),
      d("failure.max_acceleration_mps2", &o.failure.max_acceleration_mps2),
      d("failure.max_imu_accel_mps2", &o.failure.max_imu_accel_mps2),
      d("failure.max_imu_gyro_radps", &o.failure.max_imu_gyro_radps),
      d("failure.reinit_std_inflation", &o.failure.reinit_std_inflation),
      d("failure.max_position_jump_m", &o.failure.max_position_jump_m),
      d("failure.max_mean_chi2", &o.failure.max_mean_chi2),
      i("failure.max_starved_frames", &o.failure.max_starved_frames),
      i("failure.learned_divergence_frames", &o.failure.learned_divergence_frames),
      i("failure.learned_divergence_rejections", &o.failure.learned_divergence_rejections),
      i("failure.starvation_min_observed", &o.failure.starvation_min_observed),
      i("failure.starvation_min_tracks", &o.failure.starvation_min_tracks),
      choiceField("initialization", &o.initialization,
                  {InitializationMode::kStatic, InitializationMode::kDynamic, InitializationMode::kAuto}),
      d("static_init.window_s", &o.static_init.window_s),
      d("static_init.max_accel_std", &o.static_init.max_accel_std),
      d("static_init.max_gyro_std", &o.static_init.max_gyro_std),
      d("static_init.gravity_tolerance", &o.static_init.gravity_tolerance),
      d("dynamic_init.window_s", &o.dynamic_init.window_s),
      i("dynamic_init.min_frames", &o.dynamic_init.min_frames),
      i("dynamic_init.min_features", &o.dynamic_init.min_features),
      i("dynamic_init.min_observations", &o.dynamic_init.min_observations),
      d("dynamic_init.min_parallax_deg", &o.dynamic_init.min_parallax_deg),
      d("dynamic_init.max_gravity_error", &o.dynamic_init.max_gravity_error),
      d("dynamic_init.max_reprojection_rms_px", &o.dynamic_init.max_reprojection_rms_px),
      d("dynamic_init.pixel_std_px", &o.dynamic_init.pixel_std_px),
      d("dynamic_init.attitude_std_rad", &o.dynamic_init.attitude_std_rad),
      d("dynamic_init.velocity_std_mps", &o.dynamic_init.velocity_std_mps),
      b("zero_velocity.enabled", &o.zero_velocity.enabled),
      d("zero_velocity.imu_noise_multiplier", &o.zero_velocity.imu_noise_multiplier),
      d("zero_velocity.chi2_confidence", &o.zero_velocity.chi2_confidence),
      d("zero_velocity.chi2_multiplier", &o.zero_velocity.chi2_multiplier),
      i("zero_velocity.min_imu_samples", &o.zero_velocity.min_imu_samples),
      d("zero_velocity.max_disparity_px", &o.zero_velocity.max_disparity_px),
      i("zero_velocity.min_common_features", &o.zero_velocity.min_common_features),
      d("zero_velocity.max_speed_mps", &o.zero_velocity.max_speed_mps),
      b("zero_velocity.update_gyro_bias", &o.zero_velocity.update_gyro_bias),
      d("zero_velocity.velocity_noise_multiplier", &o.zero_velocity.velocity_noise_multiplier),
      b("zero_velocity.only_at_start", &o.zero_velocity.only_at_start),
      b("zero_velocity.disparity_from_last_frame", &o.zero_velocity.disparity_from_last_frame),
  };
}

class Parser {
 public:
  Parser(std::string source, SlidingWindowOptions& options) : source_(std::move(source)), fields_(fields(options)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key, const std::string& problem) const {
    const std::int64_t line = node.IsDefined() && node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
    throw InputError(source_, line, key, problem);
  }

  void parse(const YAML::Node& node, const std::string& prefix) {
    if (!node.IsDefined() || node.IsNull()) return;
    if (!node.IsMap()) fail(node, prefix, "expected a mapping of sliding-window settings");
    for (const auto& entry : node) {
      const std::string key = prefix + entry.first.as<std::string>();
      if (entry.second.IsMap()) {
        parse(entry.second, key + ".");
        continue;
      }
      Field* field = nullptr;
      for (Field& f : fields_) {
        if (f.key == key) field = &f;
      }
      if (!field) fail(entry.first, key, "unknown key");
      read(entry.second, *field);
      where_[key] = entry.second;
    }
  }

  void check(const SlidingWindowOptions& options, const YAML::Node& root) const {
    const auto problem = findOptionsProblem(options);
    if (!problem) return;
    for (const auto& [key, node] : where_) {
      if (key == problem->key || key.rfind(problem->key + ".", 0) == 0) fail(node, problem->key, problem->problem);
    }
    fail(root, problem->key, problem->problem);
  }

 private:
  void read(const YAML::Node& value, const Field& field) const {
    if (!value.IsScalar()) fail(value, field.key, "expected a scalar");
    const std::string& text = value.Scalar();
    try {
      if (field.integer) {
        const long long v = value.as<long long>();
        if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
          fail(value, field.key, "'" + text + "' is out of the integer range");
        }
        *field.integer = static_cast<int>(v);
      } else if (field.real) {
        *field.real = value.as<double>();
      } else if (field.flag) {
        *field.flag = value.as<bool>();
      } else if (!field.parse_choice(text)) {
        fail(value, field.key, "'" + text + "' is not one of: " + field.choices);
      }
    } catch (const YAML::BadConversion&) {
      fail(value, field.key,
           "'" + text + "' is not " + (field.integer ? "a whole number" : field.real ? "a number" : "true or false"));
    }
  }

  std::string source_;
  std::vector<Field> fields_;
  std::map<std::string, YAML::Node> where_;
};

}  // namespace

SlidingWindowOptions parseSlidingWindowOptions(const std::string& yaml_text, const std::string& source_name,
                                               SlidingWindowOptions defaults) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw InputError(source_name, e.mark.line + 1, "", "YAML syntax: " + e.msg);
  }
  SlidingWindowOptions options = std::move(defaults);
  if (root.IsDefined() && !root.IsNull() && !root.IsMap()) {
    throw InputError(source_name, root.Mark().line + 1, "", "expected a mapping with a `sliding_window` section");
  }
  const YAML::Node section = root.IsMap() ? root["sliding_window"] : YAML::Node();
  Parser parser(source_name, options);
  parser.parse(section, "");
  parser.check(options, section.IsDefined() ? section : root);
  return options;
}

SlidingWindowOptions slidingWindowOptionsFor(const RigCalibration& rig) {
  SlidingWindowOptions options;
  options.imu_noise = rig.imu.noise;
  options.T_B_C = rig.camera.T_B_C;
  options.time_offset_ns = rig.camera.time_offset_ns;
  options.visual.focal_length_px = 0.5 * (rig.camera.intrinsics.fx + rig.camera.intrinsics.fy);
  return options;
}

SlidingWindowOptions loadSlidingWindowOptions(const std::filesystem::path& path, SlidingWindowOptions defaults) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), 0, "", "cannot open file");
  std::stringstream text;
  text << in.rdbuf();
  return parseSlidingWindowOptions(text.str(), path.string(), std::move(defaults));
}

std::string toYaml(const SlidingWindowOptions& options) {
  SlidingWindowOptions copy = options;  // fields() binds mutable pointers; printing reads only
  std::ostringstream out;
  out.precision(10);
  out << "sliding_window:\n";
  std::string section;
  for (const Field& field : fields(copy)) {
    const auto dot = field.key.find('.');
    const std::string head = dot == std::string::npos ? "" : field.key.substr(0, dot);
    if (head != section) {
      section = head;
      if (!section.empty()) out << "  " << section << ":\n";
    }
    out << (section.empty() ? "  " : "    ") << (dot == std::string::npos ? field.key : field.key.substr(dot + 1)) << ": ";
    if (field.integer) out << *field.integer;
    if (field.real) out << *field.real;
    if (field.flag) out << (*field.flag ? "true" : "false");
    if (field.print_choice) out << field.print_choice();
    out << "\n";
  }
  return out.str();
}

}  // namespace ssf::optimizer
