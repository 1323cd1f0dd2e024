#pragma once
// Sequences rendered along REAL motions (simulator/README.md, "Real motions"):
//  - EurocFlightSimulation: a real EuRoC flight (imu0 + state_groundtruth_estimate0). The
//    real IMU and ground truth are kept unchanged (their files are copied byte for byte);
//    cam0 is rendered at 20 Hz along the ground-truth body pose interpolated at each frame
//    time, T_W_C = T_W_B * T_B_C, through the real cam0 calibration (intrinsics scaled to
//    the output resolution, radial-tangential distortion), in a room built around the
//    flight volume.
//  - KittiDriveSimulation: a real KITTI odometry drive (10 Hz cam0 poses + times). A smooth
//    spline is fitted to the body (IMU) poses, 100 Hz IMU is synthesized from it with the
//    noise model, and images are rendered at the drive's own frame times in a street world
//    along the route.
//
// Frames: W z up, gravity (0, 0, -9.81); B = IMU; C camera (x right, y down, z forward).
// KITTI's poses are T_K_C with K the first camera's frame (x right, y down, z forward);
// W is K turned so that z points up (x_W = z_K forward, y_W = -x_K left, z_W = -y_K) and
// lifted by camera_height_m, so the road under the first frame is at z = 0. KITTI's first
// camera is not exactly level (nor gravity exactly -y_K): the real tilt, a degree or so,
// is ignored.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "ssf/datasets/euroc.h"
#include "ssf/datasets/sequence.h"
#include "ssf/estimator/calibration.h"
#include "ssf/simulator/imu_synthesizer.h"
#include "ssf/simulator/real_motion_worlds.h"
#include "ssf/simulator/renderer.h"
#include "ssf/simulator/spline_fit.h"
#include "ssf/simulator/spline_trajectory.h"
#include "ssf/simulator/world.h"

namespace ssf::simulator {

struct EurocFlightOptions {
  CameraCalibration camera;      ///< full-size cam0 calibration (EuRoC's sensor.yaml: T_BS, intrinsics, radtan)
  int width = 376;               ///< output size [px]; intrinsics are scaled from camera.intrinsics
  int height = 240;              ///< [px]
  double rate_hz = 20.0;         ///< frame rate [Hz]
  std::size_t max_frames = 0;    ///< 0 = every frame in the ground-truth span; else only the first N images
  RenderOptions render;          ///< renderer settings (seed is derived from `seed`)
  RoomAroundPathOptions room;
  std::uint64_t seed = 1;        ///< world and pixel noise
};

class EurocFlightSimulation {
 public:
  /// Reads the flight at `root` (the folder holding mav0/, or mav0): IMU, sensor.yaml and
  /// ground truth are required. Throws InputError on bad input.
  EurocFlightSimulation(const std::filesystem::path& root, const EurocFlightOptions& options);
  EurocFlightSimulation(const EurocFlightSimulation&) = delete;  // the renderer refers to world_
  EurocFlightSimulation& operator=(const EurocFlightSimulation&) = delete;

  /// Real IMU and ground truth; cam0 with the frame list (image paths empty) and the
  /// calibration at the output resolution.
  const Sequence& sequence() const { return sequence_; }
  const World& world() const { return world_; }
  const Renderer& renderer() const { return *renderer_; }
  const std::filesystem::path& mav0() const { return mav0_; }
  std::size_t frameCount() const { return sequence_.cameras.front().frames.size(); }
  /// Body pose at t_ns, interpolated between the bracketing ground-truth samples
  /// (SLERP + linear), clamped to the ground-truth span.
  SE3 bodyPoseAt(TimestampNs t_ns) const;
  SE3 cameraPose(std::size_t frame) const;
  cv::Mat renderFrame(std::size_t frame) const;
  /// Smallest distance from any ground-truth position to any box or cylinder [m].
  double minClearance() const;

 private:
  EurocFlightOptions options_;
  std::filesystem::path mav0_;
  Sequence sequence_;
  World world_;
  std::unique_ptr<Renderer> renderer_;
};

/// Writes the ASL folder `out` (must not exist): rendered cam0, and imu0/data.csv,
/// imu0/sensor.yaml and state_groundtruth_estimate0/data.csv copied byte for byte from the
/// input. Atomic: a failure leaves nothing behind.
void writeEurocFlightSimulation(const EurocFlightSimulation& simulation, const std::filesystem::path& out,
                                const ProgressCallback& progress = {});

struct KittiDriveOptions {
  CameraCalibration camera;      ///< full-size camera: KITTI cam0 intrinsics and T_B_C (B = the OXTS IMU)
  int width = 620;               ///< output size [px]; intrinsics scaled from camera.intrinsics
  int height = 188;              ///< [px]
  double camera_height_m = 1.65; ///< camera over the road (KITTI's mounting) [m]
  std::size_t max_frames = 0;    ///< 0 = the whole drive; else the first N frames (IMU and ground truth cut to
                                 ///< their span; the spline and street still cover the whole drive)
  SplineFitOptions fit;          ///< spline knots and smoothing
  ImuSynthesisOptions imu = [] {  ///< noise model and rate (100 Hz, KITTI's OXTS); seed derived from `seed`
    ImuSynthesisOptions o;
    o.noise.rate_hz = 100.0;
    return o;
  }();
  RenderOptions render;
  StreetAlongRouteOptions street;
  TimestampNs start_time_ns = 1'000'000'000'000'000'000LL;  ///< timestamp of KITTI time 0 [ns]
  std::uint64_t seed = 1;        ///< world, IMU noise, pixel noise
};

/// KITTI odometry poses file (12 numbers per line, T_K_C row-major) and times file.
struct KittiPoses {
  std::vector<double> t_s;       ///< [s]
  std::vector<SE3> T_K_C;        ///< camera -> first camera frame K
};
KittiPoses readKittiPoses(const std::filesystem::path& poses, const std::filesystem::path& times);

class KittiDriveSimulation {
 public:
  KittiDriveSimulation(const KittiPoses& poses, const KittiDriveOptions& options);
  KittiDriveSimulation(const KittiDriveSimulation&) = delete;  // the renderer refers to world_
  KittiDriveSimulation& operator=(const KittiDriveSimulation&) = delete;

  const Sequence& sequence() const { return sequence_; }
  const World& world() const { return world_; }
  const Renderer& renderer() const { return *renderer_; }
  const SplineTrajectory& spline() const { return *spline_; }
  /// K (KITTI's first camera frame) -> W.
  const SE3& T_W_K() const { return T_W_K_; }
  /// The input camera poses in W, and their times on the spline clock [s].
  const std::vector<SE3>& cameraPosesW() const { return T_W_C_; }
  const std::vector<double>& poseTimes() const { return t_s_; }
  std::size_t frameCount() const { return sequence_.cameras.front().frames.size(); }
  /// Spline time [s] of frame i and the camera pose there (spline * T_B_C).
  double frameTime(std::size_t frame) const;
  SE3 cameraPose(std::size_t frame) const;
  cv::Mat renderFrame(std::size_t frame) const;
  /// Spline against every input camera pose.
  SplineFitResiduals residuals() const;

 private:
  KittiDriveOptions options_;
  SE3 T_W_K_;
  std::vector<double> t_s_;
  std::vector<SE3> T_W_C_;
  std::unique_ptr<SplineTrajectory> spline_;
  Sequence sequence_;
  World world_;
  std::unique_ptr<Renderer> renderer_;
};

/// Writes the drive as an ASL folder (rendered cam0, synthesized imu0, spline ground truth
/// at the IMU rate with velocity and biases).
void writeKittiDriveSimulation(const KittiDriveSimulation& simulation, const std::filesystem::path& out,
                               const ProgressCallback& progress = {});

}  // namespace ssf::simulator
