#include "ssf/estimator/optimizer/marginalization.h"

#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include <Eigen/Eigenvalues>

#include "ssf/estimator/optimizer/pose_manifold.h"
#include "ssf/core/so3.h"

namespace ssf::optimizer {

namespace {
using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct BlockInfo {
  int ambient_size = 0;
  int tangent_size = 0;
  bool is_pose = false;
  int tangent_offset = 0;  // in the joint [marginalized; kept] tangent vector
};

// Ceres' Corrector (Triggs et al.): scales a residual and its Jacobian so that the
// Gauss-Newton model of ρ(|r|²)/2 is |r̃|²/2 to second order.
void applyLoss(const ceres::LossFunction& loss, Eigen::VectorXd& r, Eigen::MatrixXd& J) {
  const double sq_norm = r.squaredNorm();
  double rho[3];
  loss.Evaluate(sq_norm, rho);
  const double sqrt_rho1 = std::sqrt(rho[1]);
  double alpha = 0.0;
  if (sq_norm > 0.0 && rho[2] > 0.0) alpha = 1.0 - std::sqrt(1.0 + 2.0 * sq_norm * rho[2] / rho[1]);
  if (sq_norm > 0.0 && alpha != 0.0) {
    const double a = alpha / sq_norm;
    J = sqrt_rho1 * (J - a * r * (r.transpose() * J));
  } else {
    J *= sqrt_rho1;
  }
  r *= sqrt_rho1 / (1.0 - alpha);
}

// Pseudo-inverse of a symmetric PSD matrix, eigenvalues <= eps·λ_max treated as zero.
Eigen::MatrixXd symmetricPseudoInverse(const Eigen::MatrixXd& A, double eps) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (A + A.transpose()));
  const Eigen::VectorXd& lambda = es.eigenvalues();
  const double threshold = eps * std::max(lambda.maxCoeff(), 0.0);
  const Eigen::VectorXd inv = (lambda.array() > threshold).select(lambda.array().inverse(), 0.0);
  return es.eigenvectors() * inv.asDiagonal() * es.eigenvectors().transpose();
}
}  // namespace

int LinearPrior::tangentDim() const { return std::accumulate(tangent_sizes.begin(), tangent_sizes.end(), 0); }

// ---------------------------------------------------------------------------------------------
// MarginalizationPrior

MarginalizationPrior::MarginalizationPrior(LinearPrior prior) : prior_(std::move(prior)) {
  const std::size_t n = prior_.blocks.size();
  if (prior_.ambient_sizes.size() != n || prior_.tangent_sizes.size() != n || prior_.is_pose.size() != n ||
      prior_.x0.size() != n || prior_.J.cols() != prior_.tangentDim() || prior_.J.rows() != prior_.r0.size() ||
      prior_.r0.size() == 0)
    throw std::invalid_argument("MarginalizationPrior: inconsistent or empty LinearPrior");
  set_num_residuals(static_cast<int>(prior_.r0.size()));
  for (int size : prior_.ambient_sizes) mutable_parameter_block_sizes()->push_back(size);
}

bool MarginalizationPrior::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const int n_res = static_cast<int>(prior_.r0.size());
  Eigen::Map<Eigen::VectorXd> r(residuals, n_res);
  r = prior_.r0;
  int offset = 0;
  for (std::size_t k = 0; k < prior_.blocks.size(); ++k) {
    const int tangent = prior_.tangent_sizes[k];
    const int ambient = prior_.ambient_sizes[k];
    const auto J_k = prior_.J.middleCols(offset, tangent);
    if (prior_.is_pose[k]) {
      Eigen::Matrix<double, 6, 1> dx;
      PoseManifold().Minus(parameters[k], prior_.x0[k].data(), dx.data());
      r += J_k * dx;
      if (jacobians && jacobians[k]) {
        // ∂(x ⊟ x0)/∂δ: identity on p, J_r⁻¹(Log(q0⁻¹ q)) on the rotation.
        Eigen::Map<RowMajorMatrix> out(jacobians[k], n_res, ambient);
        out.leftCols<3>() = J_k.leftCols<3>();
        out.middleCols<3>(3) = J_k.rightCols<3>() * so3::rightJacobianInverse(dx.tail<3>());
        out.col(6).setZero();
      }
    } else {
      const Eigen::Map<const Eigen::VectorXd> x(parameters[k], ambient);
      r += J_k * (x - prior_.x0[k]);
      if (jacobians && jacobians[k]) {
        Eigen::Map<RowMajorMatrix> out(jacobians[k], n_res, ambient);
        out = J_k;
      }
    }
    offset += tangent;
  }
  return true;
}

// ---------------------------------------------------------------------------------------------
// Marginalizer

void Marginalizer::setPoseBlock(double* block) { pose_blocks_.insert(block); }

void Marginalizer::addResidualBlock(const ceres::CostFunction* cost, const ceres::LossFunction* loss,
                                    const std::vector<double*>& blocks) {
  if (!cost || blocks.size() != cost->parameter_block_sizes().size())
    throw std::invalid_argument("Marginalizer::addResidualBlock: null cost or wrong number of blocks");
  residuals_.push_back(ResidualBlock{cost, loss, blocks});
}

LinearPrior Marginalizer::marginalize(const std::vector<double*>& marginalized,
                                      const MarginalizationOptions& options) const {
  // Blocks in first-seen order, split into marginalized and kept.
  std::unordered_map<const double*, BlockInfo> info;
  std::vector<double*> order;
  for (const ResidualBlock& rb : residuals_) {
    for (std::size_t k = 0; k < rb.blocks.size(); ++k) {
      double* block = rb.blocks[k];
      if (info.count(block)) continue;
      BlockInfo bi;
      bi.ambient_size = rb.cost->parameter_block_sizes()[k];
      bi.is_pose = pose_blocks_.count(block) > 0;
      if (bi.is_pose && bi.ambient_size != kPoseSize)
        throw std::invalid_argument("Marginalizer: a pose block must have 7 doubles");
      bi.tangent_size = bi.is_pose ? kPoseTangentSize : bi.ambient_size;
      info.emplace(block, bi);
      order.push_back(block);
    }
  }
  std::unordered_set<const double*> dropped(marginalized.begin(), marginalized.end());
  if (dropped.size() != marginalized.size())
    throw std::invalid_argument("Marginalizer: a block is listed twice for marginalization");
  for (const double* block : marginalized)
    if (!info.count(block)) throw std::invalid_argument("Marginalizer: a marginalized block is in no residual");
  int m = 0, n = 0;
  for (double* block : marginalized) {
    info[block].tangent_offset = m;
    m += info[block].tangent_size;
  }
  std::vector<double*> kept;
  n = m;
  for (double* block : order) {
    if (dropped.count(block)) continue;
    info[block].tangent_offset = n;
    n += info[block].tangent_size;
    kept.push_back(block);
  }
  const int k_dim = n - m;

  // H = Σ Jᵀ J, g = Σ Jᵀ r over all residuals, in tangent coordinates.
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
  Eigen::Matrix<double, kPoseSize, kPoseTangentSize, Eigen::RowMajor> lift;
  PoseManifold().PlusJacobian(nullptr, lift.data());
  for (const ResidualBlock& rb : residuals_) {
    const int n_res = rb.cost->num_residuals();
    const std::size_t n_blocks = rb.blocks.size();
    std::vector<RowMajorMatrix> ambient(n_blocks);
    std::vector<double*> jac_ptrs(n_blocks);
    for (std::size_t k = 0; k < n_blocks; ++k) {
      ambient[k].resize(n_res, info[rb.blocks[k]].ambient_size);
      jac_ptrs[k] = ambient[k].data();
    }
    Eigen::VectorXd r(n_res);
    if (!rb.cost->Evaluate(rb.blocks.data(), r.data(), jac_ptrs.data()) || !r.allFinite())
      throw std::invalid_argument("Marginalizer: a residual failed to evaluate");
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(n_res, n);
    for (std::size_t k = 0; k < n_blocks; ++k) {
      const BlockInfo& bi = info[rb.blocks[k]];
      if (bi.is_pose)
        J.middleCols(bi.tangent_offset, bi.tangent_size) += ambient[k] * lift;
      else
        J.middleCols(bi.tangent_offset, bi.tangent_size) += ambient[k];
    }
    if (rb.loss) applyLoss(*rb.loss, r, J);
    H.noalias() += J.transpose() * J;
    g.noalias() += J.transpose() * r;
  }

  // Schur complement onto the kept blocks.
  const Eigen::MatrixXd H_mm_inv = symmetricPseudoInverse(H.topLeftCorner(m, m), options.eigenvalue_epsilon);
  const Eigen::MatrixXd H_km = H.bottomLeftCorner(k_dim, m);
  const Eigen::MatrixXd H_star = H.bottomRightCorner(k_dim, k_dim) - H_km * H_mm_inv * H_km.transpose();
  const Eigen::VectorXd g_star = g.tail(k_dim) - H_km * (H_mm_inv * g.head(m));

  LinearPrior prior;
  for (double* block : kept) {
    const BlockInfo& bi = info[block];
    prior.blocks.push_back(block);
    prior.ambient_sizes.push_back(bi.ambient_size);
    prior.tangent_sizes.push_back(bi.tangent_size);
    prior.is_pose.push_back(bi.is_pose);
    prior.x0.push_back(Eigen::Map<const Eigen::VectorXd>(block, bi.ambient_size));
  }
  if (k_dim == 0) return prior;

  // H* = V Λ Vᵀ -> J = Λ^½ Vᵀ, r0 = Λ^-½ Vᵀ g* over the eigenvalues above eps·λ_max.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (H_star + H_star.transpose()));
  const Eigen::VectorXd& lambda = es.eigenvalues();
  const double threshold = options.eigenvalue_epsilon * std::max(lambda.maxCoeff(), 0.0);
  std::vector<int> keep;
  for (int i = 0; i < lambda.size(); ++i)
    if (lambda(i) > threshold) keep.push_back(i);
  const int rank = static_cast<int>(keep.size());
  prior.J.resize(rank, k_dim);
  prior.r0.resize(rank);
  for (int row = 0; row < rank; ++row) {
    const int i = keep[row];
    const double s = std::sqrt(lambda(i));
    prior.J.row(row) = s * es.eigenvectors().col(i).transpose();
    prior.r0(row) = es.eigenvectors().col(i).dot(g_star) / s;
  }
  return prior;
}

}  // namespace ssf::optimizer
