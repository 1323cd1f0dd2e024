// Writes a Sequence as an EuRoC ASL folder (the layout euroc_reader.cpp reads), built
// under a temporary name and renamed into place. Numbers are printed in their shortest
// exact form (std::to_chars), so reading the folder back gives the same doubles.
#include <charconv>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "ssf/datasets/atomic_output.h"
#include "ssf/datasets/euroc.h"
#include "ssf/datasets/sensor_yaml.h"
#include "ssf/core/input_error.h"

namespace fs = std::filesystem;

namespace ssf {
namespace {

/// Text buffer for CSV rows; one write per file instead of one stream call per number.
class CsvText {
 public:
  explicit CsvText(std::string header) : text_(std::move(header)) { text_ += '\n'; }

  void reserve(std::size_t rows, std::size_t bytes_per_row) { text_.reserve(text_.size() + rows * bytes_per_row); }
  CsvText& integer(std::int64_t value) { return append(value); }
  CsvText& number(double value) { return append(value); }
  CsvText& text(const std::string& value) {
    separate();
    text_ += value;
    return *this;
  }
  CsvText& vector(const Eigen::Vector3d& v) { return number(v.x()).number(v.y()).number(v.z()); }
  void endRow() {
    text_ += '\n';
    row_started_ = false;
  }
  const std::string& str() const { return text_; }

 private:
  template <typename T>
  CsvText& append(T value) {
    separate();
    char buffer[32];
    const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
    text_.append(buffer, result.ptr);
    return *this;
  }
  void separate() {
    if (row_started_) text_ += ',';
    row_started_ = true;
  }

  std::string text_;
  bool row_started_ = false;
};

void writeText(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw InputError(path.string(), 0, "", "cannot open for writing");
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.flush();
  if (!out) throw InputError(path.string(), 0, "", "write failed");
}

void makeFolder(const fs::path& folder) {
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw InputError(folder.string(), 0, "", "cannot create folder: " + ec.message());
}

/// Pixels from `images`, or, without a source, the frame's own file (copied when it is
/// already a PNG, re-encoded otherwise).
void writeFrameImage(const CameraStream& camera, std::size_t camera_index, std::size_t frame_index,
                     const ImageSource& images, const fs::path& target) {
  if (!images) {
    const fs::path source = camera.frames[frame_index].image_path;
    if (source.extension() == ".png") {
      std::error_code ec;
      fs::copy_file(source, target, ec);
      if (ec) throw InputError(source.string(), 0, "", "cannot copy image to " + target.string() + ": " + ec.message());
      return;
    }
  }
  const cv::Mat image = images ? images(camera_index, frame_index) : cv::imread(camera.frames[frame_index].image_path, cv::IMREAD_UNCHANGED);
  if (image.empty()) {
    throw InputError(target.string(), 0, "", "no pixels for camera " + std::to_string(camera_index) + " frame " +
                                                 std::to_string(frame_index));
  }
  bool written = false;
  try {
    written = cv::imwrite(target.string(), image);
  } catch (const cv::Exception& e) {
    throw InputError(target.string(), 0, "", std::string("cannot encode image: ") + e.what());
  }
  if (!written) throw InputError(target.string(), 0, "", "cannot write image");
}

std::string imuCsv(const std::vector<ImuSample>& imu) {
  CsvText csv(
      "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
      "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]");
  csv.reserve(imu.size(), 140);
  for (const ImuSample& s : imu) {
    csv.integer(s.t_ns).vector(s.gyro).vector(s.accel);
    csv.endRow();
  }
  return csv.str();
}

/// Full 17-column state when every row has velocity and both biases, else pose only.
std::string groundTruthCsv(const std::vector<GroundTruthState>& states) {
  bool full = true;
  for (const GroundTruthState& s : states) full = full && s.v_W && s.gyro_bias && s.accel_bias;
  std::string header =
      "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z []";
  if (full) {
    header +=
        ",v_RS_R_x [m s^-1],v_RS_R_y [m s^-1],v_RS_R_z [m s^-1],b_w_RS_S_x [rad s^-1],b_w_RS_S_y [rad s^-1],"
        "b_w_RS_S_z [rad s^-1],b_a_RS_S_x [m s^-2],b_a_RS_S_y [m s^-2],b_a_RS_S_z [m s^-2]";
  }
  CsvText csv(header);
  csv.reserve(states.size(), full ? 320 : 160);
  for (const GroundTruthState& s : states) {
    const Eigen::Quaterniond& q = s.T_W_B.rotation();
    csv.integer(s.t_ns).vector(s.T_W_B.translation()).number(q.w()).number(q.x()).number(q.y()).number(q.z());
    if (full) csv.vector(*s.v_W).vector(*s.gyro_bias).vector(*s.accel_bias);
    csv.endRow();
  }
  return csv.str();
}

}  // namespace

void writeStateCsv(const std::vector<GroundTruthState>& states, const fs::path& path) {
  // A diverged estimate must fail loudly, never reach a file as "nan" rows.
  for (const GroundTruthState& s : states) {
    const bool finite = s.T_W_B.translation().allFinite() && s.T_W_B.rotation().coeffs().allFinite() &&
                        (!s.v_W || s.v_W->allFinite()) && (!s.gyro_bias || s.gyro_bias->allFinite()) &&
                        (!s.accel_bias || s.accel_bias->allFinite());
    if (!finite) {
      throw InputError(path.string(), 0, "", "not written: the state at t = " + std::to_string(s.t_ns) +
                                                 " ns is not finite; the estimate diverged");
    }
  }
  writeFileAtomically(path, [&](std::ostream& out) { out << groundTruthCsv(states); });
}

void writeEurocAsl(const Sequence& sequence, const fs::path& out, const ImageSource& images,
                   const ProgressCallback& progress) {
  AtomicDirectory directory(out);
  const fs::path mav0 = directory.path() / "mav0";

  std::size_t total_frames = 0;
  for (const CameraStream& camera : sequence.cameras) total_frames += camera.frames.size();
  std::size_t frames_done = 0;

  for (std::size_t c = 0; c < sequence.cameras.size(); ++c) {
    const CameraStream& camera = sequence.cameras[c];
    // Folders are numbered by position (the reader names cameras after their folders).
    const fs::path folder = mav0 / ("cam" + std::to_string(c));
    makeFolder(folder / "data");
    CsvText csv("#timestamp [ns],filename");
    for (std::size_t k = 0; k < camera.frames.size(); ++k) {
      const std::string filename = std::to_string(camera.frames[k].t_ns) + ".png";
      writeFrameImage(camera, c, k, images, folder / "data" / filename);
      csv.integer(camera.frames[k].t_ns).text(filename);
      csv.endRow();
      if (progress) progress(++frames_done, total_frames);
    }
    writeText(folder / "data.csv", csv.str());
    writeText(folder / "sensor.yaml", cameraSensorYamlText(camera.calibration));
  }

  makeFolder(mav0 / "imu0");
  writeText(mav0 / "imu0" / "data.csv", imuCsv(sequence.imu));
  writeText(mav0 / "imu0" / "sensor.yaml", imuSensorYamlText(sequence.imu_calibration));

  if (!sequence.ground_truth.empty()) {
    makeFolder(mav0 / "state_groundtruth_estimate0");
    writeText(mav0 / "state_groundtruth_estimate0" / "data.csv", groundTruthCsv(sequence.ground_truth));
  }
  directory.commit();
}

}  // namespace ssf
