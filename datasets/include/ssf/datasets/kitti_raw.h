#pragma once
// KITTI raw drives (A. Geiger et al., "Vision meets Robotics: The KITTI Dataset", IJRR 2013).
//
// Layout of a download (calibration one folder up, shared by the day's drives):
//   2011_09_26/calib_cam_to_cam.txt, calib_velo_to_cam.txt, calib_imu_to_velo.txt
//   2011_09_26/2011_09_26_drive_0001_sync/      <- the drive folder passed to readKittiRaw
//     image_00/ .. image_03/  timestamps.txt, data/0000000000.png ...   (00/01 gray, 02/03 color)
//     oxts/                   timestamps.txt, data/0000000000.txt ...   (one 30-field packet each)
// "_sync" drives are synced and rectified: one oxts packet per frame (10 Hz) and
// rectified images (pinhole, no distortion). "_extract" drives are unsynced and
// unrectified: oxts at about 100 Hz and raw images (radial-tangential distortion).
//
// Frames:
//  - B (body) = the OXTS RT3003 IMU frame as KITTI defines it: x forward, y left, z up.
//    IMU samples are its ax ay az (specific force, about +9.81 on z at rest) and wx wy wz.
//  - W: by default the devkit's convertOxtsToPose frame, i.e. the first packet's body
//    frame (so W is tilted by the first roll/pitch and gravity is not exactly -z in W).
//    With KittiRawOptions::gravity_aligned_world, W is level instead: origin at the
//    first position, z up, x along the first heading.
//  - C: camera, x right, y down, z forward (rectified camera for "_sync").
// Times: timestamps.txt lines "2011-09-26 13:02:25.964389445" are UTC and become int64 ns
// since the Unix epoch, exactly.
//
// Unsynced oxts timestamps are not always monotonic in real KITTI (packets out of order,
// repeated stamps). The reader sorts the packets by time (stable) and drops packets whose
// timestamp repeats an earlier one (the first in file order is kept); KittiRawReport says
// how many were moved or dropped. Camera timestamps must be strictly increasing.
//
// Every problem is an InputError naming the file, the line and the field, including
// values outside physical ranges (|lat| >= 90 deg, angles beyond 2 pi rad, altitude beyond
// 1e6 m, extrinsic translations beyond 1 km, focal lengths outside [1, 1e6] px, rotation
// matrices off orthonormal by more than 1e-3).
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "ssf/datasets/sequence.h"
#include "ssf/estimator/calibration.h"
#include "ssf/core/se3.h"
#include "ssf/core/time.h"

namespace ssf {

enum class KittiRawLayout {
  kAuto,     ///< from the folder name ("_sync"/"_extract"), else from oxts vs image counts
  kSynced,   ///< "_sync": rectified images, one oxts packet per frame
  kExtract,  ///< "_extract": raw images, oxts at about 100 Hz
};

struct KittiRawOptions {
  std::vector<int> cameras = {0};       ///< camera indices to list: 0/1 gray (image_00/01), 2/3 color (image_02/03)
  KittiRawLayout layout = KittiRawLayout::kAuto;  ///< how the drive was downloaded
  bool gravity_aligned_world = false;   ///< W level (z up) at the first position instead of the devkit's first pose
  std::filesystem::path calibration_dir;  ///< folder with calib_*.txt; empty = the drive folder's parent
};

/// What readKittiRaw found and did, for the caller to print.
struct KittiRawReport {
  KittiRawLayout layout = KittiRawLayout::kAuto;  ///< the layout read (never kAuto)
  std::size_t oxts_packets = 0;            ///< packets listed in oxts/timestamps.txt
  std::size_t oxts_out_of_order = 0;       ///< packets earlier than a previous one (sorted into place)
  std::size_t oxts_duplicates_dropped = 0; ///< packets whose timestamp repeated an earlier one
  TimestampNs largest_oxts_gap_ns = 0;     ///< [ns] largest step between kept packets
};

/// One oxts packet (KITTI dataformat.txt), in file order.
struct OxtsPacket {
  double lat = 0, lon = 0, alt = 0;         ///< [deg], [deg], [m]
  double roll = 0, pitch = 0, yaw = 0;      ///< [rad]; yaw 0 = east, counter-clockwise positive
  double vn = 0, ve = 0, vf = 0, vl = 0, vu = 0;  ///< [m/s] north, east, forward, left, up
  Eigen::Vector3d a_B = Eigen::Vector3d::Zero();  ///< ax ay az [m/s^2], body frame (x fwd, y left, z up)
  Eigen::Vector3d a_level = Eigen::Vector3d::Zero();  ///< af al au [m/s^2], level frame
  Eigen::Vector3d w_B = Eigen::Vector3d::Zero();  ///< wx wy wz [rad/s], body frame
  Eigen::Vector3d w_level = Eigen::Vector3d::Zero();  ///< wf wl wu [rad/s], level frame
  double pos_accuracy = 0, vel_accuracy = 0;  ///< [m], [m/s]
  int navstat = 0, numsats = 0, posmode = 0, velmode = 0, orimode = 0;
};

/// Reads an oxts/data/*.txt file: exactly one line of 30 fields.
OxtsPacket readOxtsPacket(const std::filesystem::path& path);

/// R_ENU_B of a packet: Rz(yaw) Ry(pitch) Rx(roll) (OXTS RT3000 manual, as the devkit);
/// E east, N north, U up, B the body frame (x forward, y left, z up).
Eigen::Matrix3d oxtsRotation(const OxtsPacket& packet);

/// The devkit's convertOxtsToPose: Mercator projection with the scale of the first
/// latitude, R = Rz(yaw) Ry(pitch) Rx(roll), every pose relative to the first
/// (pose i = T_0^-1 T_i, the first is the identity). Empty input gives empty output.
std::vector<SE3> oxtsToPoses(const std::vector<OxtsPacket>& packets);

/// "YYYY-MM-DD HH:MM:SS[.fffffffff]" (UTC, 1 to 9 fraction digits) -> ns since the Unix
/// epoch; nullopt when malformed or out of 1900..2200.
std::optional<TimestampNs> parseKittiTimestamp(std::string_view date, std::string_view time);
/// A timestamps.txt file, one stamp per line, in file order (not checked for order).
std::vector<TimestampNs> readKittiTimestamps(const std::filesystem::path& path);

/// The calibration of a day (calib_imu_to_velo.txt, calib_velo_to_cam.txt, calib_cam_to_cam.txt).
struct KittiCalibration {
  SE3 T_velo_imu;   ///< IMU -> Velodyne (calib_imu_to_velo R, T)
  SE3 T_cam0_velo;  ///< Velodyne -> unrectified camera 0 (calib_velo_to_cam R, T)
  Eigen::Matrix3d R_rect_00 = Eigen::Matrix3d::Identity();  ///< camera 0 -> rectified camera 0
  struct Camera {
    Eigen::Vector2i size = Eigen::Vector2i::Zero();       ///< S_0i [px] raw image width, height
    Eigen::Matrix3d K = Eigen::Matrix3d::Identity();      ///< K_0i raw intrinsics
    std::array<double, 5> D{};                            ///< D_0i k1 k2 p1 p2 k3
    SE3 T_cami_cam0;                                      ///< R_0i, T_0i: camera 0 -> raw camera i
    Eigen::Vector2i rect_size = Eigen::Vector2i::Zero();  ///< S_rect_0i [px]
    Eigen::Matrix<double, 3, 4> P_rect = Eigen::Matrix<double, 3, 4>::Zero();  ///< P_rect_0i
  };
  std::array<Camera, 4> cameras;
};

/// Reads the three calib_*.txt files of `calibration_dir`.
KittiCalibration readKittiCalibration(const std::filesystem::path& calibration_dir);

/// Camera `index` (0..3) as the estimator sees it. Rectified: pinhole from P_rect_0i, no
/// distortion, T_B_C = (T_rect_i_rect0 * R_rect_00 * T_cam0_velo * T_velo_imu)^-1, where
/// T_rect_i_rect0 is the translation K^-1 P_rect_0i(:,3) (the stereo baseline). Raw: K_0i
/// and radial-tangential D_0i (k1 k2 p1 p2; camera.h has no k3, so it is dropped),
/// T_B_C = (T_cami_cam0 * T_cam0_velo * T_velo_imu)^-1.
CameraCalibration kittiCameraCalibration(const KittiCalibration& calibration, int index, bool rectified);

/// Reads a drive folder (see the top of this file). Images are listed, not loaded; every
/// listed image must exist. `report`, when given, receives what was found and done.
Sequence readKittiRaw(const std::filesystem::path& drive_dir, const KittiRawOptions& options = {},
                      KittiRawReport* report = nullptr);

}  // namespace ssf
