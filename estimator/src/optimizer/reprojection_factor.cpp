#include "ssf/estimator/optimizer/reprojection_factor.h"

namespace ssf::optimizer {

InverseDepthReprojectionFactor::InverseDepthReprojectionFactor(const Eigen::Vector2d& xy_anchor,
                                                               const Eigen::Vector2d& xy_target, const SE3& T_B_C,
                                                               double noise_std)
    : bearing_anchor_(xy_anchor.x(), xy_anchor.y(), 1.0),
      xy_target_(xy_target),
      R_B_C_(T_B_C.rotationMatrix()),
      t_B_C_(T_B_C.translation()),
      inv_std_(1.0 / noise_std) {}

bool InverseDepthReprojectionFactor::Evaluate(double const* const* parameters, double* residuals,
                                              double** jacobians) const {
  Eigen::Map<const Eigen::Vector3d> p_a(parameters[0]);
  const Eigen::Matrix3d R_a = Eigen::Map<const Eigen::Quaterniond>(parameters[0] + 3).normalized().toRotationMatrix();
  Eigen::Map<const Eigen::Vector3d> p_j(parameters[1]);
  const Eigen::Matrix3d R_j = Eigen::Map<const Eigen::Quaterniond>(parameters[1] + 3).normalized().toRotationMatrix();
  const double rho = parameters[2][0];
  if (!(rho > 0.0)) return false;

  const Eigen::Vector3d p_Ca = bearing_anchor_ / rho;
  const Eigen::Vector3d p_Ba = R_B_C_ * p_Ca + t_B_C_;
  const Eigen::Vector3d p_W = R_a * p_Ba + p_a;
  const Eigen::Vector3d p_Bj = R_j.transpose() * (p_W - p_j);
  const Eigen::Vector3d p_Cj = R_B_C_.transpose() * (p_Bj - t_B_C_);
  if (!(p_Cj.z() > kMinDepth)) return false;

  const double inv_z = 1.0 / p_Cj.z();
  Eigen::Map<Eigen::Vector2d> r(residuals);
  r = inv_std_ * (p_Cj.head<2>() * inv_z - xy_target_);
  if (!jacobians) return true;

  Eigen::Matrix<double, 2, 3> d_proj;
  d_proj << inv_z, 0.0, -p_Cj.x() * inv_z * inv_z, 0.0, inv_z, -p_Cj.y() * inv_z * inv_z;
  d_proj *= inv_std_;
  const Eigen::Matrix3d R_C_B = R_B_C_.transpose();
  const Eigen::Matrix3d A = R_C_B * R_j.transpose();
  if (jacobians[0]) {
    Eigen::Map<Eigen::Matrix<double, 2, kPoseSize, Eigen::RowMajor>> J(jacobians[0]);
    J.setZero();
    J.leftCols<3>() = d_proj * A;
    J.middleCols<3>(3) = -d_proj * A * R_a * so3::hat(p_Ba);
  }
  if (jacobians[1]) {
    Eigen::Map<Eigen::Matrix<double, 2, kPoseSize, Eigen::RowMajor>> J(jacobians[1]);
    J.setZero();
    J.leftCols<3>() = -d_proj * A;
    J.middleCols<3>(3) = d_proj * R_C_B * so3::hat(p_Bj);
  }
  if (jacobians[2]) {
    Eigen::Map<Eigen::Vector2d> J(jacobians[2]);
    J = -d_proj * A * R_a * R_B_C_ * p_Ca / rho;
  }
  return true;
}

}  // namespace ssf::optimizer
