#pragma once
// A first-order Gauss-Markov link between consecutive values of a slowly varying error
// state (the learned translation error of BiasedRelativePoseFactor):
//   b_j = φ · b_i + η,   η ~ N(0, diag(σ_η²)),   φ = exp(−1/τ),  σ_η² = σ² (1 − φ²)
// with τ the correlation time [frames] and σ² the stationary variance per axis, so that
// a chain started at N(0, σ²) stays at N(0, σ²) with lag-k correlation φ^k.
//   r = (b_j − φ b_i) / σ_η,   ∂r/∂b_i = −φ / σ_η,   ∂r/∂b_j = 1 / σ_η   (per axis)
#include <memory>

#include <ceres/sized_cost_function.h>
#include <Eigen/Core>

namespace ssf::optimizer {

class GaussMarkovFactor final : public ceres::SizedCostFunction<3, 3, 3> {
 public:
  /// `phi` in [0, 1); `innovation_std` > 0 per axis.
  GaussMarkovFactor(double phi, const Eigen::Vector3d& innovation_std);

  /// φ and σ_η for correlation time `tau_frames` (> 0) and stationary std `stationary_std`.
  static std::unique_ptr<GaussMarkovFactor> fromCorrelationTime(double tau_frames, const Eigen::Vector3d& stationary_std);

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

  double phi() const { return phi_; }
  const Eigen::Vector3d& innovationStd() const { return innovation_std_; }

 private:
  double phi_;
  Eigen::Vector3d innovation_std_;
};

}  // namespace ssf::optimizer
