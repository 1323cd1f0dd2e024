#include "ssf/estimator/optimizer/pose_manifold.h"

#include "ssf/core/so3.h"

namespace ssf::optimizer {

bool PoseManifold::Plus(const double* x, const double* delta, double* x_plus_delta) const {
  Eigen::Map<const Eigen::Vector3d> p(x);
  Eigen::Map<const Eigen::Quaterniond> q(x + 3);
  Eigen::Map<const Eigen::Vector3d> dp(delta);
  Eigen::Map<const Eigen::Vector3d> dtheta(delta + 3);
  Eigen::Map<Eigen::Vector3d> p_out(x_plus_delta);
  Eigen::Map<Eigen::Quaterniond> q_out(x_plus_delta + 3);
  p_out = p + dp;
  q_out = (q * so3::expQuat(dtheta)).normalized();
  return true;
}

bool PoseManifold::PlusJacobian(const double* /*x*/, double* jacobian) const {
  Eigen::Map<Eigen::Matrix<double, kPoseSize, kPoseTangentSize, Eigen::RowMajor>> J(jacobian);
  J.setZero();
  J.topRows<6>().setIdentity();
  return true;
}

bool PoseManifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  Eigen::Map<const Eigen::Vector3d> py(y);
  Eigen::Map<const Eigen::Quaterniond> qy(y + 3);
  Eigen::Map<const Eigen::Vector3d> px(x);
  Eigen::Map<const Eigen::Quaterniond> qx(x + 3);
  Eigen::Map<Eigen::Vector3d> dp(y_minus_x);
  Eigen::Map<Eigen::Vector3d> dtheta(y_minus_x + 3);
  dp = py - px;
  dtheta = so3::log(qx.conjugate() * qy);
  return true;
}

bool PoseManifold::MinusJacobian(const double* /*x*/, double* jacobian) const {
  Eigen::Map<Eigen::Matrix<double, kPoseTangentSize, kPoseSize, Eigen::RowMajor>> J(jacobian);
  J.setZero();
  J.leftCols<6>().setIdentity();
  return true;
}

}  // namespace ssf::optimizer
