#pragma once
// Marginalization of parameter blocks by Schur complement into a linear prior
// (VINS-Mono / OKVIS style).
//
// Usage: register every residual block that touches a block to be marginalized
// (`addResidualBlock`, with its loss; the cost function must outlive `marginalize`),
// say which blocks are poses (`setPoseBlock`, PoseManifold; the rest are Euclidean), and
// call `marginalize(blocks_to_drop)`. Every residual is linearized at the current values
// of its blocks (robust losses by Ceres' corrector), H = Σ Jᵀ J and g = Σ Jᵀ r are formed
// in tangent coordinates, and the dropped blocks m are eliminated:
//   H* = H_kk - H_km H_mm⁺ H_mk,   g* = g_k - H_km H_mm⁺ g_m
// (H_mm⁺ by eigen-decomposition, eigenvalues <= eps·λ_max dropped). H* = V Λ Vᵀ gives the
// prior residual  r(x) = r0 + J (x ⊟ x0)  with J = Λ^½ Vᵀ, r0 = Λ^-½ Vᵀ g* over the
// eigenvalues above the same eps, so ½|r|² reproduces the quadratic model of the dropped
// factors exactly (Jᵀ J = H*, Jᵀ r0 = g*).
//
// Linearization points (FEJ-consistent handling): x0 is the kept blocks' values at
// marginalization time and J stays fixed at x0 for the prior's lifetime (first-estimate
// Jacobian) — the prior never relinearizes, so it adds no spurious information along
// unobservable directions as the estimate moves. ⊟ is PoseManifold::Minus
// ([p - p0, Log(q0⁻¹ q)]); Evaluate returns J·∂(x⊟x0)/∂δ (exact: J_r⁻¹ of the rotation
// difference, not the identity VINS-Mono uses) in the first 6 ambient columns of a pose.
// The other factors on the kept blocks are still linearized at the current estimate, as
// in VINS-Mono and OKVIS (not a full FEJ estimator). When the next marginalization
// includes this prior as a residual block, its linearization is the same linear model,
// so information accumulates consistently.
#include <unordered_set>
#include <vector>

#include <ceres/cost_function.h>
#include <ceres/loss_function.h>
#include <Eigen/Core>

namespace ssf::optimizer {

struct MarginalizationOptions {
  double eigenvalue_epsilon = 1e-8;  ///< relative to the largest eigenvalue; smaller ones count as 0
};

/// The linear prior left by a marginalization: everything MarginalizationPrior needs.
struct LinearPrior {
  std::vector<double*> blocks;           ///< kept blocks touched by the marginalized factors (problem addresses)
  std::vector<int> ambient_sizes;        ///< per block: 7 for a pose, else its size
  std::vector<int> tangent_sizes;        ///< per block: 6 for a pose, else its size
  std::vector<bool> is_pose;             ///< per block: PoseManifold or Euclidean
  std::vector<Eigen::VectorXd> x0;       ///< per block: ambient values at marginalization (linearization point)
  Eigen::MatrixXd J;                     ///< rank x Σ tangent: Λ^½ Vᵀ (fixed first-estimate Jacobian)
  Eigen::VectorXd r0;                    ///< rank: residual at x0
  int tangentDim() const;                ///< Σ tangent_sizes
};

/// Prior residual r = r0 + J (x ⊟ x0) over LinearPrior::blocks, in that order.
/// Evaluate is const and stateless: safe from several Ceres threads.
class MarginalizationPrior final : public ceres::CostFunction {
 public:
  explicit MarginalizationPrior(LinearPrior prior);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  const LinearPrior& prior() const { return prior_; }
  /// The blocks to pass to Problem::AddResidualBlock with this cost.
  const std::vector<double*>& parameterBlocks() const { return prior_.blocks; }

 private:
  LinearPrior prior_;
};

class Marginalizer {
 public:
  /// Marks `block` as a 7-double pose block (PoseManifold). Unmarked blocks are Euclidean.
  void setPoseBlock(double* block);

  /// A residual block to linearize. `cost` (and `loss`, may be null) are not owned
  /// and must stay alive until `marginalize` returns; `blocks` as in AddResidualBlock.
  void addResidualBlock(const ceres::CostFunction* cost, const ceres::LossFunction* loss,
                        const std::vector<double*>& blocks);

  /// Linearizes every added residual at the blocks' current values and eliminates
  /// `marginalized`. Returns the prior on the remaining blocks those residuals touch
  /// (in first-seen order). Throws std::invalid_argument when a marginalized block is
  /// touched by no residual or listed twice, or a cost fails to evaluate. No blocks kept,
  /// or no information left (rank 0) -> r0 empty: add no MarginalizationPrior then.
  LinearPrior marginalize(const std::vector<double*>& marginalized, const MarginalizationOptions& options = {}) const;

 private:
  struct ResidualBlock {
    const ceres::CostFunction* cost;
    const ceres::LossFunction* loss;
    std::vector<double*> blocks;
  };
  std::vector<ResidualBlock> residuals_;
  std::unordered_set<const double*> pose_blocks_;
};

}  // namespace ssf::optimizer
