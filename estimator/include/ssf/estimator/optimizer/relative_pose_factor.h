#pragma once
// The learned relative-pose residual between two pose blocks (pose_manifold.h):
//   r = S · Log(ΔT⁻¹ · T_i⁻¹ · T_j)          (6, SE3 tangent order [rho; phi] of se3.h)
// with ΔT the measured T_{B(i) B(j)} and S a square-root information (upper
// triangular or diagonal, 6x6). Analytic tangent Jacobians (pose_manifold.h's
// convention: stored in the first 6 of 7 columns). With E = ΔT⁻¹ T_i⁻¹ T_j and the
// pose perturbation (δp, δθ) ≡ SE3 right perturbation ξ = [Rᵀ δp; δθ]:
//   ∂r/∂δ_j =  S Jr⁻¹(r) · diag(R_jᵀ, I)
//   ∂r/∂δ_i = −S Jr⁻¹(r) · Ad(T_j⁻¹ T_i) · diag(R_iᵀ, I)
// (E Exp(ξ_j) on the right; T_i Exp(ξ_i) gives E Exp(−Ad(T_ij⁻¹) ξ_i)).
//
// BiasedRelativePoseFactor adds the network's slowly varying translation error b as a
// state (a 3-vector block, [m] in B(i); gauss_markov_factor.h links consecutive ones): the
// measured translation is t_net − G b (G = diag(gain), 1 on the axes the state models, 0
// on axes measured white), so ΔT_b = (R_net, t_net − G b) and
//   r = S · Log(ΔT_b⁻¹ · T_i⁻¹ · T_j),   ∂r/∂b = S Jr⁻¹(r) · [R_ijᵀ G; 0]
// (b moves E's translation by R_netᵀ G δb = E's right perturbation ρ = R_Eᵀ R_netᵀ G δb = R_ijᵀ G δb).
#include <ceres/sized_cost_function.h>

#include "ssf/estimator/optimizer/pose_manifold.h"
#include "ssf/core/se3.h"

namespace ssf::optimizer {

class RelativePoseFactor final : public ceres::SizedCostFunction<6, kPoseSize, kPoseSize> {
 public:
  RelativePoseFactor(const SE3& T_i_j_measured, const Matrix6d& sqrt_information)
      : T_j_i_measured_(T_i_j_measured.inverse()), sqrt_information_(sqrt_information) {}

  /// Diagonal weighting from a tangent variance [m^2 x3, rad^2 x3] (entries > 0).
  static Matrix6d sqrtInformationFromVariance(const Vector6d& variance);

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

  const Matrix6d& sqrtInformation() const { return sqrt_information_; }

 private:
  SE3 T_j_i_measured_;   ///< ΔT⁻¹
  Matrix6d sqrt_information_;
};

class BiasedRelativePoseFactor final : public ceres::SizedCostFunction<6, kPoseSize, kPoseSize, 3> {
 public:
  BiasedRelativePoseFactor(const SE3& T_i_j_measured, const Matrix6d& sqrt_information,
                           const Eigen::Vector3d& bias_gain = Eigen::Vector3d::Ones())
      : T_i_j_measured_(T_i_j_measured), sqrt_information_(sqrt_information), bias_gain_(bias_gain) {}

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  SE3 T_i_j_measured_;   ///< ΔT, before the bias is taken off its translation
  Matrix6d sqrt_information_;
  Eigen::Vector3d bias_gain_;   ///< G's diagonal
};

/// The residual and pose Jacobians both factors share: r = S · Log(T_j_i_measured · T_i⁻¹ T_j).
/// `error` receives the unweighted tangent error; `S_Jr_inv` (may be null) S · Jr⁻¹(error).
bool evaluateRelativePose(const SE3& T_j_i_measured, const Matrix6d& sqrt_information, double const* pose_i,
                          double const* pose_j, double* residuals, double* jacobian_i, double* jacobian_j,
                          Matrix6d* S_Jr_inv, SE3* T_i_j);

}  // namespace ssf::optimizer
