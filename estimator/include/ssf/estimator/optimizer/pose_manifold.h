#pragma once
// Parameter blocks of the sliding-window problem and the manifold of a pose block.
//
// Layout (shared by every factor in estimator/optimizer/):
//  - pose block, 7 doubles: [p_W_B (x, y, z), q_W_B (x, y, z, w)] — the quaternion in
//    Eigen's memory order, so `Eigen::Map<const Eigen::Quaterniond>(x + 3)` reads it.
//  - speed-bias block, 9 doubles: [v_W (3), b_g (3), b_a (3)] (Euclidean).
// Perturbation (tangent of the pose block, 6): [δp; δθ] with
//    p ⊞ δ = p + δp,   q ⊞ δ = q ⊗ Exp(δθ)   (rotation perturbed on the right, as the
// MSCKF's ImuState).
// Jacobian convention (VINS-Mono / OKVIS): factors compute the 6-column *tangent*
// Jacobian and store it in the first 6 of the 7 ambient columns (7th column zero);
// PlusJacobian is the matching lift [I6; 0] (7x6). Ceres only uses the product
// J_ambient * PlusJacobian, so this is exact and saves the quaternion chain rule.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <ceres/manifold.h>

namespace ssf::optimizer {

constexpr int kPoseSize = 7;
constexpr int kPoseTangentSize = 6;
constexpr int kSpeedBiasSize = 9;

class PoseManifold final : public ceres::Manifold {
 public:
  int AmbientSize() const override { return kPoseSize; }
  int TangentSize() const override { return kPoseTangentSize; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  /// The lift [I6; 0] (see the header comment): factors' ambient Jacobians are tangent Jacobians.
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;
};

}  // namespace ssf::optimizer
