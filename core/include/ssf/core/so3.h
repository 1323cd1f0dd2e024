#pragma once
// SO(3) on Eigen.
//
// Conventions (fixed here for the whole project):
//  - Rotations are Hamilton unit quaternions (Eigen::Quaterniond) or 3x3 matrices.
//    R_AB maps vectors from frame B to frame A: v_A = R_AB * v_B.
//  - The tangent vector phi is a rotation vector (axis * angle, angle in [0, pi]).
//  - Exp(phi) = I + sin|phi|/|phi| [phi]x + (1-cos|phi|)/|phi|^2 [phi]x^2 (Rodrigues).
//  - Right Jacobian Jr(phi):  Exp(phi + d) ~= Exp(phi) Exp(Jr(phi) d)
//    Left  Jacobian Jl(phi):  Exp(phi + d) ~= Exp(Jl(phi) d) Exp(phi),  Jl(phi) = Jr(-phi).
//  - Estimators perturb on the right: R (+) d = R Exp(d).
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ssf::so3 {

/// Skew-symmetric matrix: hat(a) * b = a x b.
Eigen::Matrix3d hat(const Eigen::Vector3d& v);
/// Inverse of hat (reads the off-diagonal entries; no symmetry check).
Eigen::Vector3d vee(const Eigen::Matrix3d& m);

/// Rotation vector -> rotation matrix.
Eigen::Matrix3d exp(const Eigen::Vector3d& phi);
/// Rotation vector -> unit quaternion with w >= 0.
Eigen::Quaterniond expQuat(const Eigen::Vector3d& phi);
/// Rotation matrix -> rotation vector with angle in [0, pi]; accurate near 0 and near pi.
Eigen::Vector3d log(const Eigen::Matrix3d& R);
/// Unit quaternion -> rotation vector with angle in [0, pi] (q and -q give the same result).
Eigen::Vector3d log(const Eigen::Quaterniond& q);

Eigen::Matrix3d rightJacobian(const Eigen::Vector3d& phi);
Eigen::Matrix3d rightJacobianInverse(const Eigen::Vector3d& phi);
Eigen::Matrix3d leftJacobian(const Eigen::Vector3d& phi);
Eigen::Matrix3d leftJacobianInverse(const Eigen::Vector3d& phi);

/// Geodesic interpolation: R_a Exp(alpha Log(R_a^T R_b)); alpha in [0, 1] (SLERP).
Eigen::Quaterniond interpolate(const Eigen::Quaterniond& q_a, const Eigen::Quaterniond& q_b, double alpha);

/// Angle of a rotation [rad], in [0, pi].
double angle(const Eigen::Quaterniond& q);

}  // namespace ssf::so3
