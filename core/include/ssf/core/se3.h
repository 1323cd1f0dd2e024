#pragma once
// SE(3) on Eigen: a unit quaternion and a translation.
//
// Conventions:
//  - T_AB maps points from B to A: p_A = T_AB * p_B = R_AB p_B + t_AB (t_AB = p_A_B,
//    the origin of B expressed in A). Composition T_AC = T_AB * T_BC.
//  - Tangent vector xi = [rho; phi] (translation part first, then rotation vector).
//    Exp(xi) = [Exp(phi), Jl(phi) rho; 0, 1].
//  - Estimators perturb on the right: T (+) d = T Exp(d).
//  - adjoint(): Ad_T with T Exp(xi) T^-1 = Exp(Ad_T xi), in the [rho; phi] order.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ssf/core/so3.h"

namespace ssf {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

class SE3 {
 public:
  /// Identity.
  SE3() : q_(Eigen::Quaterniond::Identity()), t_(Eigen::Vector3d::Zero()) {}
  /// From rotation and translation; the quaternion is normalized.
  SE3(const Eigen::Quaterniond& q, const Eigen::Vector3d& t) : q_(q.normalized()), t_(t) {}
  SE3(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) : q_(Eigen::Quaterniond(R).normalized()), t_(t) {}
  /// From a 4x4 (or top 3x4) homogeneous matrix; the rotation block is re-orthonormalized.
  static SE3 fromMatrix(const Eigen::Matrix4d& T);
  static SE3 fromMatrix3x4(const Eigen::Matrix<double, 3, 4>& T);

  static SE3 exp(const Vector6d& xi);
  Vector6d log() const;

  SE3 inverse() const;
  SE3 operator*(const SE3& other) const { return SE3(q_ * other.q_, t_ + q_ * other.t_); }
  Eigen::Vector3d operator*(const Eigen::Vector3d& p) const { return q_ * p + t_; }

  const Eigen::Quaterniond& rotation() const { return q_; }
  Eigen::Matrix3d rotationMatrix() const { return q_.toRotationMatrix(); }
  const Eigen::Vector3d& translation() const { return t_; }
  Eigen::Matrix4d matrix() const;
  Eigen::Matrix<double, 3, 4> matrix3x4() const;
  Matrix6d adjoint() const;

  /// Geodesic interpolation a Exp(alpha Log(a^-1 b)); alpha = 0 gives a, 1 gives b.
  static SE3 interpolate(const SE3& a, const SE3& b, double alpha);
  /// Rotation SLERP and linear translation (what trajectory association uses).
  static SE3 interpolateDecoupled(const SE3& a, const SE3& b, double alpha);

 private:
  Eigen::Quaterniond q_;
  Eigen::Vector3d t_;
};

}  // namespace ssf
