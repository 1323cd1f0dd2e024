// KITTI raw drive folder: layout, oxts stream (IMU + ground truth) and camera listings.
#include <algorithm>
#include <cstdio>
#include <numeric>
#include <string>

#include <Eigen/Geometry>

#include "ssf/datasets/kitti_raw.h"
#include "ssf/core/input_error.h"

namespace ssf {
namespace {

namespace fs = std::filesystem;

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// data/0000000042.<extension>, the KITTI naming of frame 42.
fs::path framePath(const fs::path& sensor_dir, std::size_t index, const char* extension) {
  char name[32];
  std::snprintf(name, sizeof(name), "%010zu.%s", index, extension);
  return sensor_dir / "data" / name;
}

fs::path requireFolder(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_directory(path, ec)) throw InputError(path.string(), 0, "", "missing folder of the KITTI raw layout");
  return path;
}

struct OxtsStream {
  std::vector<TimestampNs> t_ns;
  std::vector<OxtsPacket> packets;
};

// Packets in time order, repeated stamps dropped (see kitti_raw.h), with the counts reported.
OxtsStream readOxtsStream(const fs::path& oxts_dir, KittiRawReport& report) {
  const fs::path stamps_path = oxts_dir / "timestamps.txt";
  const std::vector<TimestampNs> stamps = readKittiTimestamps(stamps_path);
  if (stamps.empty()) throw InputError(stamps_path.string(), 0, "", "no oxts timestamps");
  report.oxts_packets = stamps.size();

  std::vector<std::size_t> order(stamps.size());
  std::iota(order.begin(), order.end(), 0);
  TimestampNs latest = stamps.front();
  for (std::size_t i = 1; i < stamps.size(); ++i) {
    if (stamps[i] < latest) ++report.oxts_out_of_order;
    latest = std::max(latest, stamps[i]);
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return stamps[a] < stamps[b]; });

  OxtsStream stream;
  for (const std::size_t i : order) {
    if (!stream.t_ns.empty() && stamps[i] == stream.t_ns.back()) {
      ++report.oxts_duplicates_dropped;
      continue;
    }
    if (!stream.t_ns.empty()) report.largest_oxts_gap_ns = std::max(report.largest_oxts_gap_ns, stamps[i] - stream.t_ns.back());
    const fs::path packet_path = framePath(oxts_dir, i, "txt");
    std::error_code ec;
    if (!fs::is_regular_file(packet_path, ec)) {
      throw InputError(packet_path.string(), 0, "",
                       "missing oxts packet for line " + std::to_string(i + 1) + " of " + stamps_path.string());
    }
    stream.t_ns.push_back(stamps[i]);
    stream.packets.push_back(readOxtsPacket(packet_path));
  }
  return stream;
}

// Frames of one camera, in timestamps.txt order (line i <-> data/<i>.png).
CameraStream listCamera(const fs::path& camera_dir, const std::vector<TimestampNs>& stamps,
                        CameraCalibration calibration) {
  const fs::path stamps_path = camera_dir / "timestamps.txt";
  CameraStream stream;
  stream.calibration = std::move(calibration);
  stream.frames.reserve(stamps.size());
  for (std::size_t i = 0; i < stamps.size(); ++i) {
    if (i > 0 && stamps[i] <= stamps[i - 1]) {
      // Line numbers equal indices + 1: timestamps.txt has no comments or blank lines.
      throw InputError(stamps_path.string(), static_cast<std::int64_t>(i + 1), "timestamp",
                       std::string(stamps[i] == stamps[i - 1] ? "duplicate" : "non-increasing") +
                           " camera timestamp (frames are matched to images by line)");
    }
    const fs::path image = framePath(camera_dir, i, "png");
    std::error_code ec;
    if (!fs::is_regular_file(image, ec)) {
      throw InputError(image.string(), 0, "",
                       "missing image for line " + std::to_string(i + 1) + " of " + stamps_path.string());
    }
    stream.frames.push_back({stamps[i], image.string()});
  }
  return stream;
}

KittiRawLayout resolveLayout(KittiRawLayout requested, const std::string& name, std::size_t oxts_count,
                             std::size_t frame_count) {
  if (requested != KittiRawLayout::kAuto) return requested;
  if (endsWith(name, "_extract")) return KittiRawLayout::kExtract;
  if (endsWith(name, "_sync")) return KittiRawLayout::kSynced;
  return oxts_count == frame_count ? KittiRawLayout::kSynced : KittiRawLayout::kExtract;
}

}  // namespace

Sequence readKittiRaw(const fs::path& drive_dir, const KittiRawOptions& options, KittiRawReport* report) {
  fs::path drive = fs::absolute(drive_dir).lexically_normal();
  if (drive.filename().empty()) drive = drive.parent_path();  // "drive/" -> "drive"
  requireFolder(drive);
  KittiRawReport found;

  const fs::path oxts_dir = requireFolder(drive / "oxts");
  const OxtsStream oxts = readOxtsStream(oxts_dir, found);

  Sequence sequence;
  sequence.name = drive.filename().string();
  sequence.root = drive.string();

  const std::vector<SE3> T_first_B = oxtsToPoses(oxts.packets);
  // W: the first pose (devkit) or the level frame at the first position, x along the
  // first heading: R_level_first = Rz(yaw0)^T R_ENU_first = Ry(pitch0) Rx(roll0).
  const OxtsPacket& first = oxts.packets.front();
  const Eigen::Matrix3d R_first_ENU = oxtsRotation(first).transpose();
  SE3 T_W_first;
  if (options.gravity_aligned_world) {
    const Eigen::Matrix3d R_level_first =
        Eigen::AngleAxisd(first.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix().transpose() * R_first_ENU.transpose();
    T_W_first = SE3(R_level_first, Eigen::Vector3d::Zero());
  }
  sequence.imu.reserve(oxts.packets.size());
  sequence.ground_truth.reserve(oxts.packets.size());
  for (std::size_t i = 0; i < oxts.packets.size(); ++i) {
    const OxtsPacket& p = oxts.packets[i];
    sequence.imu.push_back({oxts.t_ns[i], p.w_B, p.a_B});
    GroundTruthState state;
    state.t_ns = oxts.t_ns[i];
    state.T_W_B = T_W_first * T_first_B[i];
    state.v_W = T_W_first.rotationMatrix() * (R_first_ENU * Eigen::Vector3d(p.ve, p.vn, p.vu));
    sequence.ground_truth.push_back(state);
  }
  sequence.imu_calibration.name = "oxts";
  if (oxts.t_ns.size() > 1) {
    const double duration_s = nsToSeconds(oxts.t_ns.back() - oxts.t_ns.front());
    sequence.imu_calibration.noise.rate_hz = static_cast<double>(oxts.t_ns.size() - 1) / duration_s;
  }

  const fs::path calibration_dir = options.calibration_dir.empty() ? drive.parent_path() : options.calibration_dir;
  KittiCalibration calibration;
  if (!options.cameras.empty()) calibration = readKittiCalibration(calibration_dir);
  for (const int index : options.cameras) {
    if (index < 0 || index > 3) {
      throw InputError(drive.string(), 0, "cameras", "KITTI camera index " + std::to_string(index) + " is not 0..3");
    }
    const fs::path camera_dir = requireFolder(drive / ("image_0" + std::to_string(index)));
    const std::vector<TimestampNs> stamps = readKittiTimestamps(camera_dir / "timestamps.txt");
    // The layout decides the calibration; it needs the frame count when the name does not tell.
    if (found.layout == KittiRawLayout::kAuto) {
      found.layout = resolveLayout(options.layout, sequence.name, found.oxts_packets, stamps.size());
    }
    const bool rectified = found.layout == KittiRawLayout::kSynced;
    sequence.cameras.push_back(listCamera(camera_dir, stamps, kittiCameraCalibration(calibration, index, rectified)));
  }
  if (found.layout == KittiRawLayout::kAuto) {
    found.layout = resolveLayout(options.layout, sequence.name, found.oxts_packets, found.oxts_packets);
  }
  if (report) *report = found;
  return sequence;
}

}  // namespace ssf
