#include "network_frame.h"

#include "ssf/core/so3.h"

namespace ssf::learned {

NetworkFrame::NetworkFrame(const std::string& frame, const SE3& T_B_C, const SE3& T_B_I)
    : camera_(frame == "camera"),
      T_B_C_(T_B_C),
      R_C_I_(T_B_C.rotationMatrix().transpose() * T_B_I.rotationMatrix()),
      // In the camera frame the rig's extrinsics are already applied: the mirror is the
      // plain diag(-1, 1, 1) of a rig whose camera is its body and IMU frame.
      mirror_(camera_ ? MirrorAugmentation() : MirrorAugmentation(T_B_C, T_B_I)) {}

std::array<float, 6> NetworkFrame::targetOf(const SE3& T_prev_curr_body) const {
  const SE3 T = camera_ ? T_B_C_.inverse() * T_prev_curr_body * T_B_C_ : T_prev_curr_body;
  const Eigen::Vector3d r = so3::log(T.rotation());
  const Eigen::Vector3d& t = T.translation();
  return {static_cast<float>(t.x()), static_cast<float>(t.y()), static_cast<float>(t.z()),
          static_cast<float>(r.x()), static_cast<float>(r.y()), static_cast<float>(r.z())};
}

void NetworkFrame::imuWindowToNetwork(std::vector<float>& window, int channels) const {
  if (!camera_) return;
  for (std::size_t base = 0; base + static_cast<std::size_t>(channels) <= window.size(); base += channels) {
    for (int block = 0; block < 6; block += 3) {
      const Eigen::Vector3d v(window[base + block], window[base + block + 1], window[base + block + 2]);
      const Eigen::Vector3d rotated = R_C_I_ * v;
      for (int c = 0; c < 3; ++c) window[base + block + c] = static_cast<float>(rotated[c]);
    }
  }
}

SE3 NetworkFrame::bodyMotionOf(const std::array<double, 6>& pose) const {
  const SE3 T(so3::expQuat(Eigen::Vector3d(pose[3], pose[4], pose[5])), Eigen::Vector3d(pose[0], pose[1], pose[2]));
  return camera_ ? T_B_C_ * T * T_B_C_.inverse() : T;
}

std::array<double, 6> NetworkFrame::bodyVariancesOf(const std::array<double, 6>& variances) const {
  if (!camera_) return variances;
  const Eigen::Matrix3d squared = T_B_C_.rotationMatrix().cwiseAbs2();
  std::array<double, 6> body{};
  for (int block = 0; block < 6; block += 3) {
    const Eigen::Vector3d mapped =
        squared * Eigen::Vector3d(variances[block], variances[block + 1], variances[block + 2]);
    for (int i = 0; i < 3; ++i) body[block + i] = mapped[i];
  }
  return body;
}

}  // namespace ssf::learned
