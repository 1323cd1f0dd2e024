#pragma once
// SE(3) right Jacobian and its inverse in the [rho; phi] order of se3.h (Barfoot,
// "State Estimation for Robotics", §7.1.5):
//   Jl(xi) = [Jl(phi), Q(rho, phi); 0, Jl(phi)],   Jr(xi) = Jl(-xi),
//   Log(Exp(xi) Exp(d)) ~= xi + Jr(xi)^-1 d.
// The relative-pose residual linearizes its Log through Jr^-1.
#include "ssf/core/se3.h"

namespace ssf::optimizer {

/// The coupling block Q(rho, phi) of the SE(3) left Jacobian (series below 1e-2 rad).
Eigen::Matrix3d se3LeftJacobianQ(const Eigen::Vector3d& rho, const Eigen::Vector3d& phi);
/// SE(3) right Jacobian Jr(xi), xi = [rho; phi].
Matrix6d se3RightJacobian(const Vector6d& xi);
/// Its closed-form inverse [Jr(phi)^-1, -Jr^-1 Q(-xi) Jr^-1; 0, Jr(phi)^-1].
Matrix6d se3RightJacobianInverse(const Vector6d& xi);

}  // namespace ssf::optimizer
