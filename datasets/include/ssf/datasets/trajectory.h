#pragma once
// Stamped pose trajectories and their file formats.
//  - TUM:   "t_s tx ty tz qx qy qz qw" per line (seconds, Hamilton quaternion x,y,z,w).
//  - KITTI: 12 numbers per line, the row-major 3x4 pose; times from a separate file
//           (one time in seconds per line) or the frame index at 10 Hz when absent.
//  - EuRoC CSV: "#timestamp [ns],p_x,p_y,p_z,q_w,q_x,q_y,q_z[,...]" (quaternion w first);
//           state_groundtruth_estimate0/data.csv reads as one.
//
// Reading is strict: every problem is an InputError naming file, line and field.
// Quaternions must be unit to within kQuaternionNormTolerance (then they are
// normalized); a larger deviation is an error, since it means a wrong column order
// or a corrupt file rather than rounding. KITTI rotation blocks must be orthonormal
// to within the same tolerance (then re-orthonormalized). Times are parsed from
// their decimal text straight to integer nanoseconds, so "1403636579.763555527"
// keeps every digit; writers print times the same way and every double with the
// shortest text that reads back to the same value.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ssf/core/se3.h"
#include "ssf/core/stamped_pose.h"
#include "ssf/core/time.h"

namespace ssf {

enum class TrajectoryFormat { kTum, kKitti, kEurocCsv };

/// Largest accepted | |q| - 1 | for a quaternion (or ||R^T R - I||_max for a KITTI
/// rotation block) before it is an error; smaller deviations are normalized away.
constexpr double kQuaternionNormTolerance = 1e-3;

/// "tum" | "kitti" | "euroc" for the format.
std::string toString(TrajectoryFormat format);

/// "tum" | "kitti" | "euroc"; nullopt otherwise.
std::optional<TrajectoryFormat> trajectoryFormatFromString(const std::string& name);
/// From the extension and first data line: .csv -> EuRoC, 12 columns -> KITTI, 8 -> TUM.
TrajectoryFormat detectTrajectoryFormat(const std::filesystem::path& path);

/// Throws InputError (file, line, field) on malformed rows, non-finite values, and
/// non-increasing or duplicate timestamps.
Trajectory readTrajectory(const std::filesystem::path& path, TrajectoryFormat format,
                          const std::optional<std::filesystem::path>& kitti_times = std::nullopt);

/// Writes atomically (temporary name, then rename). KITTI drops the times; pass
/// `kitti_times_out` to write them beside. A non-finite pose is an InputError
/// naming the path and the pose's time, and nothing is written.
void writeTrajectory(const Trajectory& trajectory, const std::filesystem::path& path, TrajectoryFormat format,
                     const std::optional<std::filesystem::path>& kitti_times_out = std::nullopt);

}  // namespace ssf
