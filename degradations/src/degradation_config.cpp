#include "ssf/degradations/degradation_config.h"

#include <sstream>

#include "config_fields.h"
#include "ssf/core/config_reader.h"
#include "ssf/core/input_error.h"

namespace ssf {
namespace detail {
namespace {

void addEventFields(DegradationEventOptions& event, std::vector<ConfigField>& fields) {
  fields.push_back({"probability", &event.probability, nullptr, 0.0, 1.0, "chance an event starts at a frame"});
  fields.push_back({"duration_frames", nullptr, &event.duration_frames, 1, 1e6, "frames or IMU windows per event"});
}

}  // namespace

std::vector<ConfigField> topLevelFields(DegradationConfig& c) {
  return {
      {"reference_width", nullptr, &c.reference_width, 1, 1e5, "px"},
      {"reference_height", nullptr, &c.reference_height, 1, 1e5, "px"},
  };
}

std::vector<ConfigSection> kindSections(DegradationConfig& c) {
  std::vector<ConfigSection> sections;
  auto add = [&](DegradationKind kind, DegradationEventOptions& event, std::vector<ConfigField> extra) {
    ConfigSection section{kind, {}};
    addEventFields(event, section.fields);
    section.fields.insert(section.fields.end(), extra.begin(), extra.end());
    sections.push_back(std::move(section));
  };
  add(DegradationKind::kOcclusion, c.occlusion.event,
      {{"patch_width", nullptr, &c.occlusion.patch_width, 1, 1e5, "px at the reference resolution"},
       {"patch_height", nullptr, &c.occlusion.patch_height, 1, 1e5, "px at the reference resolution"},
       {"fill_value", nullptr, &c.occlusion.fill_value, 0, 255, "grey level"}});
  add(DegradationKind::kBlurNoise, c.blur_noise.event,
      {{"sigma_px", &c.blur_noise.sigma_px, nullptr, 1e-3, 1e3, "px at the reference resolution"},
       {"salt_pepper_fraction", &c.blur_noise.salt_pepper_fraction, nullptr, 0.0, 1.0, "fraction of pixels"}});
  add(DegradationKind::kMissingImage, c.missing_image.event, {});
  add(DegradationKind::kImuNoiseBias, c.imu_noise_bias.event,
      {{"accel_noise_std", &c.imu_noise_bias.accel_noise_std, nullptr, 0.0, 1e3, "m/s^2 per sample"},
       {"gyro_bias", &c.imu_noise_bias.gyro_bias, nullptr, 0.0, 1e2, "rad/s, norm"}});
  add(DegradationKind::kMissingImu, c.missing_imu.event, {});
  add(DegradationKind::kSpatialMisalignment, c.spatial_misalignment.event,
      {{"min_angle_deg", &c.spatial_misalignment.min_angle_deg, nullptr, 0.0, 180.0, "deg"},
       {"max_angle_deg", &c.spatial_misalignment.max_angle_deg, nullptr, 0.0, 180.0, "deg"}});
  add(DegradationKind::kTemporalMisalignment, c.temporal_misalignment.event,
      {{"min_shift_s", &c.temporal_misalignment.min_shift_s, nullptr, 0.0, 10.0, "s, magnitude"},
       {"max_shift_s", &c.temporal_misalignment.max_shift_s, nullptr, 0.0, 10.0, "s, magnitude; sign random"}});
  return sections;
}

std::string rangeProblem(const ConfigField& field) {
  const double value = field.real ? *field.real : static_cast<double>(*field.integer);
  if (!(value >= field.min && value <= field.max)) {
    std::ostringstream out;
    out << "value " << value << " out of range [" << field.min << ", " << field.max << "]";
    return out.str();
  }
  return {};
}

std::string crossFieldProblem(const DegradationConfig& c, DegradationKind kind, std::string* key) {
  if (kind == DegradationKind::kSpatialMisalignment &&
      c.spatial_misalignment.min_angle_deg > c.spatial_misalignment.max_angle_deg) {
    *key = "min_angle_deg";
    return "must not exceed max_angle_deg";
  }
  if (kind == DegradationKind::kTemporalMisalignment &&
      c.temporal_misalignment.min_shift_s > c.temporal_misalignment.max_shift_s) {
    *key = "min_shift_s";
    return "must not exceed max_shift_s";
  }
  return {};
}

}  // namespace detail

DegradationConfig degradationPreset(const std::string& name) {
  DegradationConfig config;
  if (name == "none") return config;
  if (name == "vision") {
    config.occlusion.event.probability = 0.10;
    config.blur_noise.event.probability = 0.10;
    config.missing_image.event.probability = 0.10;
    return config;
  }
  if (name == "all") {
    DegradationConfig all;
    for (auto& section : detail::kindSections(all)) *section.fields.front().real = 0.05;  // probability
    return all;
  }
  throw InputError("preset", 0, name, "unknown degradation preset (known: none, vision, all)");
}

void validateDegradationConfig(const DegradationConfig& config, const std::string& source_name) {
  DegradationConfig copy = config;
  for (const auto& field : detail::topLevelFields(copy)) {
    const std::string problem = detail::rangeProblem(field);
    if (!problem.empty()) throw InputError(source_name, 0, field.key, problem);
  }
  for (const auto& section : detail::kindSections(copy)) {
    for (const auto& field : section.fields) {
      const std::string problem = detail::rangeProblem(field);
      if (!problem.empty()) throw InputError(source_name, 0, toString(section.kind) + "." + field.key, problem);
    }
    std::string key;
    const std::string problem = detail::crossFieldProblem(copy, section.kind, &key);
    if (!problem.empty()) throw InputError(source_name, 0, toString(section.kind) + "." + key, problem);
  }
}

std::string toYaml(const DegradationConfig& config) {
  DegradationConfig copy = config;
  auto number = [](const detail::ConfigField& field) {
    if (field.integer) return std::to_string(*field.integer);
    std::string text = config::formatReal(*field.real);
    // Keep floats recognisable as floats for a reader.
    if (text.find_first_of(".e") == std::string::npos) text += ".0";
    return text;
  };
  std::ostringstream out;
  out << "seed: " << copy.seed << "\n";
  for (const auto& field : detail::topLevelFields(copy)) {
    out << field.key << ": " << number(field) << "  # " << field.unit << "\n";
  }
  for (const auto& section : detail::kindSections(copy)) {
    out << toString(section.kind) << ":\n";
    for (const auto& field : section.fields) {
      out << "  " << field.key << ": " << number(field) << "  # " << field.unit << "\n";
    }
  }
  return out.str();
}

}  // namespace ssf
