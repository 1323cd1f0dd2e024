#pragma once
// Classical visual residual: a KLT track's landmark as the inverse depth ρ along its
// bearing in the anchor camera (the first frame of the window that observed it),
// reprojected into a later frame j (normalized image coordinates, z = 1):
//   p_Ca = [x_a, y_a, 1] / ρ
//   p_W  = R_a (R_BC p_Ca + t_BC) + p_a                 (anchor body pose T_W_a)
//   p_Cj = R_BCᵀ (R_jᵀ (p_W − p_j) − t_BC)             (target body pose T_W_j)
//   r    = (p_Cj.xy / p_Cj.z − xy_j) / σ                 (2, σ in normalized units)
// Parameter blocks: anchor pose (7), target pose (7), inverse depth (1); the
// camera-IMU extrinsic T_B_C is fixed. Analytic tangent Jacobians with the pose
// perturbation of pose_manifold.h (p + δp, R Exp(δθ)):
//   ∂p_Cj/∂δp_j = −A,  ∂p_Cj/∂δθ_j = R_CB [p_Bj]x,   A = R_CB R_jᵀ, p_Bj = R_jᵀ (p_W − p_j)
//   ∂p_Cj/∂δp_a =  A,  ∂p_Cj/∂δθ_a = −A R_a [p_Ba]x, p_Ba = R_BC p_Ca + t_BC
//   ∂p_Cj/∂ρ    = −A R_a R_BC p_Ca / ρ
// A point behind (or nearly at) the target camera makes Evaluate return false, so
// Ceres rejects that step instead of following a sign-flipped projection.
#include <ceres/sized_cost_function.h>

#include "ssf/estimator/optimizer/pose_manifold.h"
#include "ssf/core/se3.h"

namespace ssf::optimizer {

class InverseDepthReprojectionFactor final : public ceres::SizedCostFunction<2, kPoseSize, kPoseSize, 1> {
 public:
  /// xy_* are undistorted normalized coordinates; noise_std in normalized units (pixel std / focal).
  InverseDepthReprojectionFactor(const Eigen::Vector2d& xy_anchor, const Eigen::Vector2d& xy_target, const SE3& T_B_C,
                                 double noise_std);

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

  static constexpr double kMinDepth = 1e-3;  ///< [m] in the target camera; nearer is an invalid step

 private:
  Eigen::Vector3d bearing_anchor_;   ///< (x_a, y_a, 1)
  Eigen::Vector2d xy_target_;
  Eigen::Matrix3d R_B_C_;
  Eigen::Vector3d t_B_C_;
  double inv_std_;
};

}  // namespace ssf::optimizer
