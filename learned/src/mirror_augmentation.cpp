#include "mirror_augmentation.h"

#include "ssf/core/so3.h"

namespace ssf::learned {

MirrorAugmentation::MirrorAugmentation(const SE3& T_B_C, const SE3& T_B_I) : T_B_C_(T_B_C) {
  const Eigen::Matrix3d R = T_B_C.rotationMatrix();
  const Eigen::Matrix3d M = Eigen::Vector3d(-1.0, 1.0, 1.0).asDiagonal();
  M_B_ = R * M * R.transpose();
  M_I_ = T_B_I.rotationMatrix().transpose() * M_B_ * T_B_I.rotationMatrix();
  offset_ = (Eigen::Matrix3d::Identity() - M_B_) * T_B_C.translation();
}

std::array<float, 6> MirrorAugmentation::mirrorTarget(const std::array<float, 6>& target) const {
  const Eigen::Vector3d t(target[0], target[1], target[2]);
  const Eigen::Vector3d r(target[3], target[4], target[5]);
  // S T S with S p = M_B p + offset: R' = M_B R M_B, t' = M_B (R offset + t) + offset.
  const Eigen::Vector3d t_mirrored = M_B_ * (so3::exp(r) * offset_ + t) + offset_;
  const Eigen::Vector3d r_mirrored = -(M_B_ * r);
  return {static_cast<float>(t_mirrored.x()), static_cast<float>(t_mirrored.y()),
          static_cast<float>(t_mirrored.z()), static_cast<float>(r_mirrored.x()),
          static_cast<float>(r_mirrored.y()), static_cast<float>(r_mirrored.z())};
}

SE3 MirrorAugmentation::meanWithMirrored(const SE3& T, const SE3& T_mirrored_stream) const {
  const SE3 T_C_B = T_B_C_.inverse();
  const SE3 a = T_C_B * T * T_B_C_;
  const SE3 b = T_C_B * T_mirrored_stream * T_B_C_;
  // The camera-frame mirror: t -> M t, r -> -M r with M = diag(-1, 1, 1).
  const Eigen::Vector3d flip_t(-1.0, 1.0, 1.0), flip_r(1.0, -1.0, -1.0);
  const Eigen::Vector3d t = 0.5 * (a.translation() + flip_t.cwiseProduct(b.translation()));
  const Eigen::Vector3d r = 0.5 * (so3::log(a.rotation()) + flip_r.cwiseProduct(so3::log(b.rotation())));
  return T_B_C_ * SE3(so3::expQuat(r), t) * T_C_B;
}

void MirrorAugmentation::mirrorImuWindow(std::vector<float>& window, int channels) const {
  for (std::size_t base = 0; base + static_cast<std::size_t>(channels) <= window.size(); base += channels) {
    const Eigen::Vector3d gyro(window[base], window[base + 1], window[base + 2]);
    const Eigen::Vector3d accel(window[base + 3], window[base + 4], window[base + 5]);
    const Eigen::Vector3d gyro_mirrored = -(M_I_ * gyro);
    const Eigen::Vector3d accel_mirrored = M_I_ * accel;
    for (int c = 0; c < 3; ++c) {
      window[base + c] = static_cast<float>(gyro_mirrored[c]);
      window[base + 3 + c] = static_cast<float>(accel_mirrored[c]);
    }
  }
}

}  // namespace ssf::learned
