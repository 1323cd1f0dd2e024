// Reads the EuRoC ASL folder layout:
//   mav0/camN/data.csv        "#timestamp [ns],filename", images in camN/data/, camN/sensor.yaml
//   mav0/imu0/data.csv        "#timestamp [ns],w_RS_S_x..z [rad s^-1],a_RS_S_x..z [m s^-2]", sensor.yaml
//   mav0/state_groundtruth_estimate0/data.csv (optional)
//                             17 columns: t, p(3), q(w,x,y,z), v(3), b_w(3), b_a(3); or 8: t, p, q
// Every problem is an InputError naming the file, line and column.
#include <cmath>
#include <filesystem>
#include <string>
#include <unordered_set>
#include <vector>

#include "ssf/datasets/csv_reader.h"
#include "ssf/datasets/euroc.h"
#include "ssf/datasets/imu_limits.h"
#include "ssf/datasets/sensor_yaml.h"
#include "ssf/core/input_error.h"

namespace fs = std::filesystem;

namespace ssf {
namespace {

constexpr double kQuaternionNormTolerance = 1e-2;  // |‖q‖ - 1| accepted before normalizing

const std::vector<std::string_view> kImuColumns = {"timestamp", "w_RS_S_x", "w_RS_S_y", "w_RS_S_z",
                                                   "a_RS_S_x",  "a_RS_S_y", "a_RS_S_z"};
const std::vector<std::string_view> kCameraColumns = {"timestamp", "filename"};
const std::vector<std::string_view> kGroundTruthColumns = {
    "timestamp", "p_RS_R_x", "p_RS_R_y", "p_RS_R_z", "q_RS_w",     "q_RS_x",     "q_RS_y",     "q_RS_z",    "v_RS_R_x",
    "v_RS_R_y",  "v_RS_R_z", "b_w_RS_S_x", "b_w_RS_S_y", "b_w_RS_S_z", "b_a_RS_S_x", "b_a_RS_S_y", "b_a_RS_S_z"};
constexpr std::size_t kPoseOnlyColumns = 8;

/// Rejects timestamps that repeat or go backwards, naming the earlier line.
class MonotonicTime {
 public:
  void check(const CsvReader& csv, TimestampNs t_ns) {
    if (line_ > 0 && t_ns <= last_ns_) {
      csv.fail("timestamp", std::string(t_ns == last_ns_ ? "duplicate timestamp " : "timestamp goes backwards: ") +
                                std::to_string(t_ns) + " after " + std::to_string(last_ns_) + " on line " +
                                std::to_string(line_));
    }
    last_ns_ = t_ns;
    line_ = csv.lineNumber();
  }

 private:
  TimestampNs last_ns_ = 0;
  std::int64_t line_ = 0;
};

void requireFolder(const fs::path& folder, const std::string& expected) {
  if (!fs::is_directory(folder)) {
    throw InputError(folder.string(), 0, "", "missing folder; expected " + expected);
  }
}

void requireFile(const fs::path& file, const std::string& expected) {
  if (!fs::is_regular_file(file)) throw InputError(file.string(), 0, "", "missing file; expected " + expected);
}

/// The mav0 folder for `root` (the folder holding mav0/, or mav0 itself).
fs::path findMav0(const fs::path& root) {
  if (!fs::is_directory(root)) throw InputError(root.string(), 0, "", "no such folder (expected an EuRoC ASL dataset)");
  if (fs::is_directory(root / "mav0")) return root / "mav0";
  if (fs::is_directory(root / "imu0")) return root;
  throw InputError(root.string(), 0, "",
                   "not an EuRoC ASL folder: expected mav0/ holding imu0/ (and cam0/, state_groundtruth_estimate0/)");
}

std::vector<ImuSample> readImuCsv(const fs::path& path, const ImuLimits& limits) {
  CsvReader csv(path.string());
  std::vector<ImuSample> samples;
  // 200 Hz rows are ~130 bytes; reserving from the file size avoids regrowth on long flights.
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (!ec) samples.reserve(static_cast<std::size_t>(size / 100));
  MonotonicTime time;
  while (csv.next()) {
    csv.expectFields(kImuColumns);
    ImuSample& s = samples.emplace_back();
    s.t_ns = csv.int64(0, kImuColumns[0]);
    time.check(csv, s.t_ns);
    for (int i = 0; i < 3; ++i) {
      s.gyro[i] = csv.number(static_cast<std::size_t>(1 + i), kImuColumns[1 + i]);
      requirePlausibleImu(csv, kImuColumns[1 + i], s.gyro[i], ImuQuantity::kAngularRate, limits);
    }
    for (int i = 0; i < 3; ++i) {
      s.accel[i] = csv.number(static_cast<std::size_t>(4 + i), kImuColumns[4 + i]);
      requirePlausibleImu(csv, kImuColumns[4 + i], s.accel[i], ImuQuantity::kAcceleration, limits);
    }
  }
  if (samples.empty()) throw InputError(path.string(), 0, "", "no IMU samples (only a header?)");
  return samples;
}

Eigen::Vector3d readVector(const CsvReader& csv, std::size_t first) {
  return {csv.number(first, kGroundTruthColumns[first]), csv.number(first + 1, kGroundTruthColumns[first + 1]),
          csv.number(first + 2, kGroundTruthColumns[first + 2])};
}

std::vector<GroundTruthState> readGroundTruthCsv(const fs::path& path) {
  CsvReader csv(path.string());
  std::vector<GroundTruthState> states;
  std::size_t columns = 0;  // fixed by the first row: 17 (full state) or 8 (pose only)
  std::int64_t first_row_line = 0;
  MonotonicTime time;
  while (csv.next()) {
    if (columns == 0) {
      columns = csv.fieldCount();
      first_row_line = csv.lineNumber();
      if (columns != kGroundTruthColumns.size() && columns != kPoseOnlyColumns) {
        csv.fail("", "expected 17 fields (t, p, q, v, b_w, b_a) or 8 (t, p, q), found " + std::to_string(columns));
      }
    }
    if (csv.fieldCount() != columns) {
      csv.fail(csv.fieldCount() < columns ? std::string(kGroundTruthColumns[csv.fieldCount()]) : "",
               "expected " + std::to_string(columns) + " fields as on line " + std::to_string(first_row_line) +
                   ", found " + std::to_string(csv.fieldCount()) +
                   (csv.fieldCount() < columns ? " (truncated row)" : " (extra fields)"));
    }
    GroundTruthState& state = states.emplace_back();
    state.t_ns = csv.int64(0, kGroundTruthColumns[0]);
    time.check(csv, state.t_ns);
    const Eigen::Vector3d p = readVector(csv, 1);
    const Eigen::Quaterniond q(csv.number(4, kGroundTruthColumns[4]), csv.number(5, kGroundTruthColumns[5]),
                               csv.number(6, kGroundTruthColumns[6]), csv.number(7, kGroundTruthColumns[7]));
    if (std::abs(q.norm() - 1.0) > kQuaternionNormTolerance) {
      csv.fail("q_RS_w", "quaternion norm " + std::to_string(q.norm()) + " is not 1");
    }
    state.T_W_B = SE3(q, p);
    if (columns == kGroundTruthColumns.size()) {
      state.v_W = readVector(csv, 8);
      state.gyro_bias = readVector(csv, 11);
      state.accel_bias = readVector(csv, 14);
    }
  }
  return states;
}

/// Names of the plain files in `folder`, listed once so that checking thousands of
/// images costs one directory scan rather than one stat per image.
std::unordered_set<std::string> listFiles(const fs::path& folder) {
  std::unordered_set<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (!entry.is_directory()) names.insert(entry.path().filename().string());
  }
  return names;
}

CameraStream readCamera(const fs::path& folder, const std::string& name) {
  const std::string layout = "(" + name + "/data.csv, " + name + "/data/ with the images, " + name + "/sensor.yaml)";
  requireFile(folder / "sensor.yaml", "the camera calibration " + layout);
  requireFile(folder / "data.csv", "the image list \"#timestamp [ns],filename\" " + layout);
  requireFolder(folder / "data", "the images listed in data.csv " + layout);

  CameraStream stream;
  stream.calibration = readCameraSensorYaml(folder / "sensor.yaml", name);
  const fs::path data_folder = folder / "data";
  const std::unordered_set<std::string> present = listFiles(data_folder);
  CsvReader csv((folder / "data.csv").string());
  MonotonicTime time;
  while (csv.next()) {
    csv.expectFields(kCameraColumns);
    FrameRef& frame = stream.frames.emplace_back();
    frame.t_ns = csv.int64(0, kCameraColumns[0]);
    time.check(csv, frame.t_ns);
    const std::string filename(csv.text(1));
    if (filename.empty()) csv.fail("filename", "empty file name");
    if (fs::path(filename).is_absolute()) csv.fail("filename", "'" + filename + "' must be relative to data/");
    const fs::path image = data_folder / filename;
    // error_code overload: an over-long or otherwise unstat-able name is "absent",
    // reported as bad input, not a filesystem exception.
    std::error_code status_error;
    const bool exists = filename.find('/') == std::string::npos ? present.count(filename) > 0
                                                                : fs::is_regular_file(image, status_error);
    if (!exists) csv.fail("filename", "image listed but absent: " + image.string());
    frame.image_path = image.string();
  }
  // As for imu0/data.csv: a camera folder listing no image is a broken export, not a camera.
  if (stream.frames.empty()) {
    throw InputError((folder / "data.csv").string(), 0, "", "no image rows (only a header?); remove " + name +
                                                                "/ if the dataset has no such camera");
  }
  return stream;
}

}  // namespace

Sequence readEurocAsl(const fs::path& root) {
  const fs::path mav0 = findMav0(root);
  Sequence sequence;
  sequence.root = root.string();
  const fs::path named = mav0.filename() == "mav0" ? mav0.parent_path() : mav0;
  sequence.name = fs::absolute(named).lexically_normal().filename().string();
  if (sequence.name.empty()) sequence.name = fs::absolute(named).lexically_normal().parent_path().filename().string();

  const fs::path imu_folder = mav0 / "imu0";
  const std::string imu_layout = "(imu0/data.csv with \"#timestamp [ns],w_RS_S_x,w_RS_S_y,w_RS_S_z,a_RS_S_x,"
                                 "a_RS_S_y,a_RS_S_z\", imu0/sensor.yaml with the noise model)";
  requireFolder(imu_folder, "the IMU stream " + imu_layout);
  requireFile(imu_folder / "data.csv", "the IMU samples " + imu_layout);
  requireFile(imu_folder / "sensor.yaml", "the IMU calibration " + imu_layout);
  sequence.imu_calibration = readImuSensorYaml(imu_folder / "sensor.yaml", "imu0");
  sequence.imu = readImuCsv(imu_folder / "data.csv", readImuLimits(imu_folder / "sensor.yaml"));

  for (int i = 0;; ++i) {
    const std::string name = "cam" + std::to_string(i);
    if (!fs::exists(mav0 / name)) break;
    sequence.cameras.push_back(readCamera(mav0 / name, name));
  }

  const fs::path gt_folder = mav0 / "state_groundtruth_estimate0";
  if (fs::exists(gt_folder)) {
    requireFile(gt_folder / "data.csv", "the ground truth (17 columns t,p,q(w,x,y,z),v,b_w,b_a or 8 columns t,p,q)");
    sequence.ground_truth = readGroundTruthCsv(gt_folder / "data.csv");
  }
  return sequence;
}

}  // namespace ssf
