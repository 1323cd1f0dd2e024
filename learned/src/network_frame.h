#pragma once
// The frame the network's IMU input and pose output are expressed in (network.frame;
// torch-free).
//
// "body": targets are T_{B(k-1) B(k)} and IMU samples stay in the sensor frame, as every
// model before the camera frame was trained. The rigs disagree on what the body axes
// mean (KITTI's x is forward, EuRoC's x is up), so one model has to learn each rig's
// axes, and one set of per-axis statistics normalizes forward speed and climb rate alike.
// "camera": targets are T_{C(k-1) C(k)} = T_C_B T_{B(k-1) B(k)} T_B_C and IMU samples are
// rotated into the camera frame (R_C_I; the lever arm is left to the network). Every rig
// then shares the axes: z forward, x right, y down. The left-right mirror is
// diag(-1, 1, 1) in this frame, through the camera centre.
#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "mirror_augmentation.h"
#include "ssf/core/se3.h"

namespace ssf::learned {

class NetworkFrame {
 public:
  /// `frame`: body | camera (NetworkConfig::frame).
  NetworkFrame(const std::string& frame, const SE3& T_B_C, const SE3& T_B_I);

  bool isCamera() const { return camera_; }

  /// A body motion T_{B(k-1) B(k)} as the network's target (t [m], rotation vector [rad]).
  std::array<float, 6> targetOf(const SE3& T_prev_curr_body) const;
  /// Rotates an interleaved window (gyro 0..2, accel 3..5 of `channels` floats per sample)
  /// from the IMU sensor frame into the network frame, in place.
  void imuWindowToNetwork(std::vector<float>& window, int channels) const;

  /// The network's answer (t, rotation vector) in its frame, as a body motion.
  SE3 bodyMotionOf(const std::array<double, 6>& pose) const;
  /// Per-axis variances of (t, r) in the network frame, as per-axis body variances (the
  /// diagonal of R var R^T: the network predicts no correlations).
  std::array<double, 6> bodyVariancesOf(const std::array<double, 6>& variances) const;

  /// The left-right mirror acting on targets and IMU windows of this frame.
  const MirrorAugmentation& mirror() const { return mirror_; }

 private:
  bool camera_ = false;
  SE3 T_B_C_;
  Eigen::Matrix3d R_C_I_;
  MirrorAugmentation mirror_;
};

}  // namespace ssf::learned
