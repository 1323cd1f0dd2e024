#include "mirror_augmentation.h"

#include "ssf/estimator/so3.h"

namespace ssf::learned {

MirrorAugmentation::MirrorAugmentation(const SE3& T_B_C, const SE3& T_B_I) {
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
