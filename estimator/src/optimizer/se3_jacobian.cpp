#include "ssf/estimator/optimizer/se3_jacobian.h"

#include <cmath>

namespace ssf::optimizer {

Eigen::Matrix3d se3LeftJacobianQ(const Eigen::Vector3d& rho, const Eigen::Vector3d& phi) {
  const Eigen::Matrix3d R = so3::hat(rho);
  const Eigen::Matrix3d P = so3::hat(phi);
  const double theta = phi.norm();
  // Coefficients of Barfoot (7.86); their numerators cancel to O(theta^3..5), so below
  // 1e-2 rad the two-term series (truncation below 1e-8 relative) is more accurate.
  double c1, c2, c3;
  if (theta < 1e-2) {
    const double t2 = theta * theta;
    c1 = 1.0 / 6.0 - t2 / 120.0;
    c2 = 1.0 / 24.0 - t2 / 720.0;
    c3 = 1.0 / 120.0 - t2 / 2520.0;
  } else {
    const double t2 = theta * theta, t3 = t2 * theta, t4 = t3 * theta, t5 = t4 * theta;
    const double s = std::sin(theta), c = std::cos(theta);
    c1 = (theta - s) / t3;
    c2 = (t2 + 2.0 * c - 2.0) / (2.0 * t4);
    c3 = (2.0 * theta - 3.0 * s + theta * c) / (2.0 * t5);
  }
  return 0.5 * R + c1 * (P * R + R * P + P * R * P) + c2 * (P * P * R + R * P * P - 3.0 * P * R * P) +
         c3 * (P * R * P * P + P * P * R * P);
}

Matrix6d se3RightJacobian(const Vector6d& xi) {
  const Vector6d minus = -xi;
  const Eigen::Matrix3d J = so3::leftJacobian(minus.tail<3>());
  Matrix6d out = Matrix6d::Zero();
  out.topLeftCorner<3, 3>() = J;
  out.bottomRightCorner<3, 3>() = J;
  out.topRightCorner<3, 3>() = se3LeftJacobianQ(minus.head<3>(), minus.tail<3>());
  return out;
}

Matrix6d se3RightJacobianInverse(const Vector6d& xi) {
  const Vector6d minus = -xi;
  const Eigen::Matrix3d J_inv = so3::leftJacobianInverse(minus.tail<3>());
  Matrix6d out = Matrix6d::Zero();
  out.topLeftCorner<3, 3>() = J_inv;
  out.bottomRightCorner<3, 3>() = J_inv;
  out.topRightCorner<3, 3>() = -J_inv * se3LeftJacobianQ(minus.head<3>(), minus.tail<3>()) * J_inv;
  return out;
}

}  // namespace ssf::optimizer
