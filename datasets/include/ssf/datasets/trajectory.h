#pragma once
// Stamped pose trajectories and their file formats.
//  - TUM:   "t_s tx ty tz qx qy qz qw" per line (seconds, Hamilton quaternion x,y,z,w).
//  - KITTI: 12 numbers per line, the row-major 3x4 pose; times from a separate file
//           (one time in seconds per line) or the frame index at 10 Hz when absent.
//  - EuRoC CSV: "#timestamp [ns],p_x,p_y,p_z,q_w,q_x,q_y,q_z[,...]" (quaternion w first);
//           state_groundtruth_estimate0/data.csv reads as one.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ssf/estimator/se3.h"
#include "ssf/estimator/time.h"

namespace ssf {

struct StampedPose {
  TimestampNs t_ns = 0;
  SE3 T_W_B;  ///< pose of the tracked frame in the trajectory's world frame
};

using Trajectory = std::vector<StampedPose>;

enum class TrajectoryFormat { kTum, kKitti, kEurocCsv };

/// "tum" | "kitti" | "euroc"; nullopt otherwise.
std::optional<TrajectoryFormat> trajectoryFormatFromString(const std::string& name);
/// From the extension and first data line: .csv -> EuRoC, 12 columns -> KITTI, 8 -> TUM.
TrajectoryFormat detectTrajectoryFormat(const std::filesystem::path& path);

/// Throws InputError (file, line, field) on malformed rows, non-finite values, and
/// non-increasing or duplicate timestamps.
Trajectory readTrajectory(const std::filesystem::path& path, TrajectoryFormat format,
                          const std::optional<std::filesystem::path>& kitti_times = std::nullopt);

/// Writes atomically (temporary name, then rename). KITTI drops the times; pass
/// `kitti_times_out` to write them beside.
void writeTrajectory(const Trajectory& trajectory, const std::filesystem::path& path, TrajectoryFormat format,
                     const std::optional<std::filesystem::path>& kitti_times_out = std::nullopt);

}  // namespace ssf
