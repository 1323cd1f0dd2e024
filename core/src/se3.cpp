#include "ssf/core/se3.h"

#include <Eigen/SVD>

namespace ssf {
namespace {
Eigen::Matrix3d nearestRotation(const Eigen::Matrix3d& M) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  return svd.matrixU() * D * svd.matrixV().transpose();
}
}  // namespace

SE3 SE3::fromMatrix(const Eigen::Matrix4d& T) {
  return SE3(nearestRotation(T.topLeftCorner<3, 3>()), T.topRightCorner<3, 1>());
}

SE3 SE3::fromMatrix3x4(const Eigen::Matrix<double, 3, 4>& T) {
  return SE3(nearestRotation(T.leftCols<3>()), T.col(3));
}

SE3 SE3::exp(const Vector6d& xi) {
  const Eigen::Vector3d rho = xi.head<3>();
  const Eigen::Vector3d phi = xi.tail<3>();
  return SE3(so3::expQuat(phi), so3::leftJacobian(phi) * rho);
}

Vector6d SE3::log() const {
  const Eigen::Vector3d phi = so3::log(q_);
  Vector6d xi;
  xi << so3::leftJacobianInverse(phi) * t_, phi;
  return xi;
}

SE3 SE3::inverse() const {
  const Eigen::Quaterniond q_inv = q_.conjugate();
  return SE3(q_inv, -(q_inv * t_));
}

Eigen::Matrix4d SE3::matrix() const {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = rotationMatrix();
  T.topRightCorner<3, 1>() = t_;
  return T;
}

Eigen::Matrix<double, 3, 4> SE3::matrix3x4() const { return matrix().topRows<3>(); }

Matrix6d SE3::adjoint() const {
  const Eigen::Matrix3d R = rotationMatrix();
  Matrix6d Ad = Matrix6d::Zero();
  Ad.topLeftCorner<3, 3>() = R;
  Ad.topRightCorner<3, 3>() = so3::hat(t_) * R;
  Ad.bottomRightCorner<3, 3>() = R;
  return Ad;
}

SE3 SE3::interpolate(const SE3& a, const SE3& b, double alpha) {
  return a * SE3::exp(alpha * (a.inverse() * b).log());
}

SE3 SE3::interpolateDecoupled(const SE3& a, const SE3& b, double alpha) {
  return SE3(so3::interpolate(a.rotation(), b.rotation(), alpha), (1.0 - alpha) * a.translation() + alpha * b.translation());
}

}  // namespace ssf
