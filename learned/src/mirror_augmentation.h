#pragma once
// Left-right mirror augmentation (torch-free). A horizontally flipped image pair is what
// the same rig would see moving through the world mirrored about a vertical plane, so a
// flipped pair gets the mirrored motion as its target and a mirrored IMU window. This
// balances left and right turns in the training set: without it the vision-only model
// added a constant turn of its own on KITTI 10 (+0.08 deg per frame, 91 deg over the
// drive; `ssf evaluate`'s motion bias), which heading drift turns into segment error
// (learned/models/README.md).
//
// With M = diag(-1, 1, 1) the reflection of the camera's x axis and the camera-to-body
// extrinsic T_B_C, the reflection in the body frame is S = T_B_C M T_B_C^-1 (a plane
// through the camera centre) and a body motion T maps to S T S:
//   rotation  R' = M_B R M_B, so its rotation vector is r' = -M_B r (M_B = R_B_C M R_B_C^T);
//   gyro      w' = -M_B w (an axial vector);
//   accel     f' = M_B f (gravity lies in the mirror plane of a vertical-plane world);
// IMU samples in a sensor frame I use M_I = R_B_I^T M_B R_B_I instead.
// The accelerometer mapping is exact when the camera centre lies on the body's mirror
// plane; otherwise it leaves out the lever-arm terms of an offset (I - M_B) p_B_C
// (KITTI's camera sits 0.31 m to the side of the body origin: w^2 * 0.62 m, about
// 0.06 m/s^2 in a 0.3 rad/s turn). The target is exact in every case.
#include <array>
#include <vector>

#include <Eigen/Core>

#include "ssf/core/se3.h"

namespace ssf::learned {

class MirrorAugmentation {
 public:
  explicit MirrorAugmentation(const SE3& T_B_C = SE3(), const SE3& T_B_I = SE3());

  /// Target (t [m], rotation vector [rad]) of the mirrored motion.
  std::array<float, 6> mirrorTarget(const std::array<float, 6>& target) const;
  /// Mirrors an interleaved IMU window of `channels` floats per sample in place:
  /// gyro (0..2), accel (3..5); further channels (the window length) are kept.
  void mirrorImuWindow(std::vector<float>& window, int channels) const;

  /// The mean of a body motion T and the mirror of `T_mirrored_stream` (the answer for the
  /// mirrored pair), taken on (t, rotation vector) in the camera frame, where the mirror is
  /// linear: so the mean for the mirrored world is exactly the mirror of this mean.
  SE3 meanWithMirrored(const SE3& T, const SE3& T_mirrored_stream) const;

  const Eigen::Matrix3d& bodyReflection() const { return M_B_; }

 private:
  Eigen::Matrix3d M_B_;     ///< the reflection's linear part in the body frame
  Eigen::Matrix3d M_I_;     ///< the same in the IMU sensor frame
  Eigen::Vector3d offset_;  ///< (I - M_B) p_B_C: S p = M_B p + offset
  SE3 T_B_C_;
};

}  // namespace ssf::learned
