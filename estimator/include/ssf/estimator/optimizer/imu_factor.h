#pragma once
// IMU preintegration residual between keyframes i and j (Forster et al. 2017), with
// analytic Jacobians.
//
// Parameter blocks (pose_manifold.h layout): pose_i (7), speedbias_i (9), pose_j (7),
// speedbias_j (9). Residual (15, PreintegrationIndex order), before whitening:
//   r_R  = Log( ΔR(bg_i)ᵀ R_iᵀ R_j )
//   r_v  = R_iᵀ (v_j - v_i - g Δt) - Δv(bg_i, ba_i)
//   r_p  = R_iᵀ (p_j - p_i - v_i Δt - ½ g Δt²) - Δp(bg_i, ba_i)
//   r_bg = bg_j - bg_i
//   r_ba = ba_j - ba_i
// with the first-order bias-corrected deltas of ImuPreintegration, g = kGravityW
// (0, 0, -9.81), and whitened as S r, Sᵀ S = Σ⁻¹ (the preintegration's 15x15 covariance).
// Jacobians: pose blocks get the tangent Jacobian ([δp, δθ], right perturbation) in the
// first 6 of 7 columns and a zero 7th column (PoseManifold convention); speed-bias
// blocks are Euclidean.
#include <memory>

#include <ceres/sized_cost_function.h>

#include "ssf/estimator/optimizer/imu_preintegration.h"
#include "ssf/estimator/optimizer/pose_manifold.h"

namespace ssf::optimizer {

class ImuFactor final : public ceres::SizedCostFunction<kPreintegrationDim, kPoseSize, kSpeedBiasSize, kPoseSize,
                                                        kSpeedBiasSize> {
 public:
  /// Shares the preintegration (the window keeps it to repropagate). The sqrt
  /// information is computed here, once: make the factor after the last
  /// integrate/repropagate (a factor is cheap: one 15x15 LLT). Throws
  /// std::invalid_argument when the preintegration is null, empty, or its covariance
  /// is not positive definite.
  explicit ImuFactor(std::shared_ptr<const ImuPreintegration> preintegration);

  /// Const and stateless: safe from several Ceres threads (as long as nobody
  /// repropagates the shared preintegration during a solve).
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

  /// Unwhitened residual (for tests and diagnostics), same order as Evaluate's.
  Eigen::Matrix<double, kPreintegrationDim, 1> rawResidual(const double* pose_i, const double* speedbias_i,
                                                           const double* pose_j, const double* speedbias_j) const;

  const ImuPreintegration& preintegration() const { return *preintegration_; }
  const PreintegrationCovariance& sqrtInformation() const { return sqrt_information_; }

 private:
  std::shared_ptr<const ImuPreintegration> preintegration_;
  PreintegrationCovariance sqrt_information_;
};

}  // namespace ssf::optimizer
