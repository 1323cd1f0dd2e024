#include "ssf/datasets/sensor_yaml.h"

#include <cmath>
#include <limits>
#include <fstream>
#include <sstream>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "ssf/core/config_reader.h"
#include "ssf/datasets/atomic_output.h"
#include "ssf/core/input_error.h"

namespace ssf {
namespace {

constexpr double kRotationTolerance = 1e-6;  // max |R^T R - I| entry accepted before re-orthonormalizing

/// Looks keys up in one parsed file and turns every problem into an InputError
/// naming the file, the 1-based line of the offending node and the key.
class YamlFields {
 public:
  YamlFields(std::string file, YAML::Node root) : file_(std::move(file)), root_(std::move(root)) {
    if (!root_.IsMap()) fail(root_, "", "expected a map of keys (is this a sensor.yaml?)");
  }

  const YAML::Node& root() const { return root_; }

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key, const std::string& problem) const {
    config::Location{file_, key}.fail(node, problem);
  }

  /// `map[key]`; a missing key is reported at the line of the enclosing map (0 for the top level).
  YAML::Node require(const YAML::Node& map, const std::string& key, const std::string& qualified) const {
    const YAML::Node node = map[key];
    if (!node.IsDefined() || node.IsNull()) {
      const int line = (&map == &root_ || map.Mark().line < 0) ? 0 : map.Mark().line + 1;
      throw InputError(file_, line, qualified, "required key is missing");
    }
    return node;
  }

  // EuRoC's format, not ours: the configuration reader's scalar readers, keys checked by the caller.
  double number(const YAML::Node& node, const std::string& key) const {
    return config::readReal(node, {file_, key}, -std::numeric_limits<double>::max(), std::numeric_limits<double>::max());
  }

  int integer(const YAML::Node& node, const std::string& key) const {
    return static_cast<int>(config::readInteger(node, {file_, key}, std::numeric_limits<int>::min(),
                                                std::numeric_limits<int>::max()));
  }

  std::string text(const YAML::Node& node, const std::string& key) const { return config::readText(node, {file_, key}); }

  std::vector<double> numbers(const YAML::Node& node, const std::string& key, std::size_t expected_size) const {
    if (!node.IsSequence()) fail(node, key, "expected a list of " + std::to_string(expected_size) + " numbers");
    if (node.size() != expected_size) {
      fail(node, key, "expected " + std::to_string(expected_size) + " numbers, found " + std::to_string(node.size()));
    }
    std::vector<double> values;
    values.reserve(node.size());
    for (const auto& element : node) values.push_back(number(element, key));
    return values;
  }

  double positive(const YAML::Node& map, const std::string& key) const {
    const YAML::Node node = require(map, key, key);
    const double value = number(node, key);
    if (!(value > 0)) fail(node, key, "must be positive, got " + node.Scalar());
    return value;
  }

  double nonNegative(const YAML::Node& map, const std::string& key) const {
    const YAML::Node node = require(map, key, key);
    const double value = number(node, key);
    if (value < 0) fail(node, key, "must not be negative, got " + node.Scalar());
    return value;
  }

  /// T_BS: {cols: 4, rows: 4, data: [16 numbers, row-major]} with a rigid-body matrix.
  SE3 transform(const std::string& key) const {
    const YAML::Node node = require(root_, key, key);
    if (!node.IsMap()) fail(node, key, "expected a map with cols, rows and data");
    const int cols = integer(require(node, "cols", key + ".cols"), key + ".cols");
    const int rows = integer(require(node, "rows", key + ".rows"), key + ".rows");
    if (cols != 4 || rows != 4) {
      fail(node, key, "expected a 4x4 matrix, got " + std::to_string(rows) + "x" + std::to_string(cols));
    }
    const YAML::Node data_node = require(node, "data", key + ".data");
    const std::vector<double> data = numbers(data_node, key + ".data", 16);
    Eigen::Matrix4d T;
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) T(r, c) = data[static_cast<std::size_t>(4 * r + c)];
    }
    if (T.row(3) != Eigen::RowVector4d(0, 0, 0, 1)) fail(data_node, key + ".data", "last row must be 0 0 0 1");
    const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
    const double orthogonality_error = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (orthogonality_error > kRotationTolerance || R.determinant() <= 0) {
      fail(data_node, key + ".data", "rotation block is not a rotation (|R^T R - I| = " +
                                         config::formatReal(orthogonality_error) + ", det = " + config::formatReal(R.determinant()) + ")");
    }
    return SE3::fromMatrix(T);
  }

 private:
  std::string file_;
  YAML::Node root_;
};

YAML::Node loadYaml(const std::string& text, const std::string& file_label) { return config::loadText(text, file_label); }

std::string readText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), 0, "", "cannot open file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::size_t expectedCoefficientCount(DistortionModel model) {
  return model == DistortionModel::kNone ? 0 : 4;
}

/// The name EuRoC's own files use, so written folders look like the originals.
std::string eurocDistortionName(DistortionModel model) {
  switch (model) {
    case DistortionModel::kRadialTangential: return "radial-tangential";
    case DistortionModel::kEquidistant: return "equidistant";
    case DistortionModel::kNone: break;
  }
  return "none";
}

void appendTransform(std::ostringstream& out, const SE3& T) {
  const Eigen::Matrix4d M = T.matrix();
  out << "T_BS:\n  cols: 4\n  rows: 4\n  data: [";
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      out << config::formatReal(M(r, c));
      if (r != 3 || c != 3) out << (c == 3 ? ",\n         " : ", ");
    }
  }
  out << "]\n";
}

template <typename Container>
std::string formatList(const Container& values) {
  std::string text = "[";
  bool first = true;
  for (const auto value : values) {
    if (!first) text += ", ";
    text += config::formatReal(static_cast<double>(value));
    first = false;
  }
  return text + "]";
}

}  // namespace

CameraCalibration parseCameraSensorYaml(const std::string& text, const std::string& file_label,
                                        const std::string& name) {
  const YamlFields yaml(file_label, loadYaml(text, file_label));
  const YAML::Node& root = yaml.root();
  CameraCalibration calibration;
  calibration.name = name;
  calibration.T_B_C = yaml.transform("T_BS");
  calibration.rate_hz = yaml.positive(root, "rate_hz");

  const YAML::Node resolution_node = yaml.require(root, "resolution", "resolution");
  const std::vector<double> resolution = yaml.numbers(resolution_node, "resolution", 2);
  for (const double size : resolution) {
    if (!(size >= 1) || size != std::floor(size) || size > 1e6) {
      yaml.fail(resolution_node, "resolution", "width and height must be positive whole pixel counts");
    }
  }
  CameraIntrinsics& k = calibration.intrinsics;
  k.width = static_cast<int>(resolution[0]);
  k.height = static_cast<int>(resolution[1]);

  const YAML::Node model_node = yaml.require(root, "camera_model", "camera_model");
  const std::string model = yaml.text(model_node, "camera_model");
  if (model != "pinhole") yaml.fail(model_node, "camera_model", "'" + model + "' is not supported (expected pinhole)");

  const YAML::Node intrinsics_node = yaml.require(root, "intrinsics", "intrinsics");
  const std::vector<double> intrinsics = yaml.numbers(intrinsics_node, "intrinsics", 4);
  if (!(intrinsics[0] > 0) || !(intrinsics[1] > 0)) {
    yaml.fail(intrinsics_node, "intrinsics", "focal lengths fu, fv must be positive");
  }
  k.fx = intrinsics[0];
  k.fy = intrinsics[1];
  k.cx = intrinsics[2];
  k.cy = intrinsics[3];

  const YAML::Node distortion_node = yaml.require(root, "distortion_model", "distortion_model");
  const std::string distortion = yaml.text(distortion_node, "distortion_model");
  const auto distortion_model = distortionModelFromString(distortion);
  if (!distortion_model) {
    yaml.fail(distortion_node, "distortion_model",
              "'" + distortion + "' is not supported (expected radial-tangential, radtan, equidistant or none)");
  }
  k.distortion = *distortion_model;
  const YAML::Node coefficients_node = root["distortion_coefficients"];
  if (k.distortion == DistortionModel::kNone && (!coefficients_node.IsDefined() || coefficients_node.IsNull())) {
    k.coeffs.clear();
  } else {
    yaml.require(root, "distortion_coefficients", "distortion_coefficients");
    k.coeffs = yaml.numbers(coefficients_node, "distortion_coefficients", expectedCoefficientCount(k.distortion));
  }

  const YAML::Node shift_node = root["timeshift_cam_imu"];
  if (shift_node.IsDefined() && !shift_node.IsNull()) {
    const double shift_s = yaml.number(shift_node, "timeshift_cam_imu");
    if (std::abs(shift_s) > 1e6) yaml.fail(shift_node, "timeshift_cam_imu", "implausibly large time shift [s]");
    calibration.time_offset_ns = secondsToNs(shift_s);
  }
  return calibration;
}

ImuCalibration parseImuSensorYaml(const std::string& text, const std::string& file_label, const std::string& name) {
  const YamlFields yaml(file_label, loadYaml(text, file_label));
  const YAML::Node& root = yaml.root();
  ImuCalibration calibration;
  calibration.name = name;
  calibration.T_B_I = yaml.transform("T_BS");
  calibration.noise.rate_hz = yaml.positive(root, "rate_hz");
  calibration.noise.gyro_noise_density = yaml.nonNegative(root, "gyroscope_noise_density");
  calibration.noise.gyro_random_walk = yaml.nonNegative(root, "gyroscope_random_walk");
  calibration.noise.accel_noise_density = yaml.nonNegative(root, "accelerometer_noise_density");
  calibration.noise.accel_random_walk = yaml.nonNegative(root, "accelerometer_random_walk");
  return calibration;
}

ImuLimits parseImuLimits(const std::string& text, const std::string& file_label) {
  const YamlFields yaml(file_label, loadYaml(text, file_label));
  ImuLimits limits;
  const YAML::Node accel = yaml.root()["accelerometer_range"];
  if (accel.IsDefined() && !accel.IsNull()) {
    limits.accel_mps2 = yaml.positive(yaml.root(), "accelerometer_range");
    limits.accel_from_sensor = true;
  }
  const YAML::Node gyro = yaml.root()["gyroscope_range"];
  if (gyro.IsDefined() && !gyro.IsNull()) {
    limits.gyro_radps = yaml.positive(yaml.root(), "gyroscope_range");
    limits.gyro_from_sensor = true;
  }
  return limits;
}

ImuLimits readImuLimits(const std::filesystem::path& path) { return parseImuLimits(readText(path), path.string()); }

CameraCalibration readCameraSensorYaml(const std::filesystem::path& path, const std::string& name) {
  return parseCameraSensorYaml(readText(path), path.string(), name);
}

ImuCalibration readImuSensorYaml(const std::filesystem::path& path, const std::string& name) {
  return parseImuSensorYaml(readText(path), path.string(), name);
}

std::string cameraSensorYamlText(const CameraCalibration& calibration) {
  const CameraIntrinsics& k = calibration.intrinsics;
  std::ostringstream out;
  out << "%YAML:1.0\n"
      << "# General sensor definitions (written by ssf).\n"
      << "sensor_type: camera\n"
      << "comment: " << calibration.name << "\n\n"
      << "# Sensor extrinsics wrt. the body-frame: p_B = T_BS * p_S.\n";
  appendTransform(out, calibration.T_B_C);
  out << "\n# Camera specific definitions.\n"
      << "rate_hz: " << config::formatReal(calibration.rate_hz) << "\n"
      << "resolution: [" << k.width << ", " << k.height << "]\n"
      << "camera_model: pinhole\n"
      << "intrinsics: " << formatList(std::vector<double>{k.fx, k.fy, k.cx, k.cy}) << "  # fu, fv, cu, cv\n"
      << "distortion_model: " << eurocDistortionName(k.distortion) << "\n"
      << "distortion_coefficients: " << formatList(k.coeffs) << "\n"
      << "timeshift_cam_imu: " << config::formatReal(nsToSeconds(calibration.time_offset_ns))
      << "  # [s], t_imu = t_cam + timeshift_cam_imu\n";
  return out.str();
}

std::string imuSensorYamlText(const ImuCalibration& calibration) {
  const ImuNoise& noise = calibration.noise;
  std::ostringstream out;
  out << "%YAML:1.0\n"
      << "# IMU sensor definitions (written by ssf).\n"
      << "sensor_type: imu\n"
      << "comment: " << calibration.name << "\n\n"
      << "# Sensor extrinsics wrt. the body-frame: p_B = T_BS * p_S.\n";
  appendTransform(out, calibration.T_B_I);
  out << "rate_hz: " << config::formatReal(noise.rate_hz) << "\n\n"
      << "# Inertial sensor noise model parameters (continuous time).\n"
      << "gyroscope_noise_density: " << config::formatReal(noise.gyro_noise_density) << "  # [rad/s/sqrt(Hz)]\n"
      << "gyroscope_random_walk: " << config::formatReal(noise.gyro_random_walk) << "  # [rad/s^2/sqrt(Hz)]\n"
      << "accelerometer_noise_density: " << config::formatReal(noise.accel_noise_density) << "  # [m/s^2/sqrt(Hz)]\n"
      << "accelerometer_random_walk: " << config::formatReal(noise.accel_random_walk) << "  # [m/s^3/sqrt(Hz)]\n";
  return out.str();
}

void writeCameraSensorYaml(const CameraCalibration& calibration, const std::filesystem::path& path) {
  const std::string text = cameraSensorYamlText(calibration);
  writeFileAtomically(path, [&](std::ostream& out) { out << text; });
}

void writeImuSensorYaml(const ImuCalibration& calibration, const std::filesystem::path& path) {
  const std::string text = imuSensorYamlText(calibration);
  writeFileAtomically(path, [&](std::ostream& out) { out << text; });
}

}  // namespace ssf
