#include "ssf/estimator/optimizer/gauss_markov_factor.h"

#include <cmath>
#include <stdexcept>

namespace ssf::optimizer {

GaussMarkovFactor::GaussMarkovFactor(double phi, const Eigen::Vector3d& innovation_std)
    : phi_(phi), innovation_std_(innovation_std) {
  if (!(phi >= 0.0 && phi < 1.0)) throw std::invalid_argument("GaussMarkovFactor: phi must be in [0, 1)");
  if (!(innovation_std.array() > 0.0).all() || !innovation_std.allFinite()) {
    throw std::invalid_argument("GaussMarkovFactor: innovation std must be finite and > 0");
  }
}

std::unique_ptr<GaussMarkovFactor> GaussMarkovFactor::fromCorrelationTime(double tau_frames, const Eigen::Vector3d& stationary_std) {
  if (!(tau_frames > 0.0)) throw std::invalid_argument("GaussMarkovFactor: correlation time must be > 0");
  const double phi = std::exp(-1.0 / tau_frames);
  return std::make_unique<GaussMarkovFactor>(phi, stationary_std * std::sqrt(1.0 - phi * phi));
}

bool GaussMarkovFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const Eigen::Map<const Eigen::Vector3d> b_i(parameters[0]);
  const Eigen::Map<const Eigen::Vector3d> b_j(parameters[1]);
  Eigen::Map<Eigen::Vector3d> r(residuals);
  const Eigen::Vector3d weight = innovation_std_.cwiseInverse();
  r = weight.cwiseProduct(b_j - phi_ * b_i);
  if (!jacobians) return true;
  if (jacobians[0]) {
    Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> J(jacobians[0]);
    J = (-phi_ * weight).asDiagonal();
  }
  if (jacobians[1]) {
    Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> J(jacobians[1]);
    J = weight.asDiagonal();
  }
  return true;
}

}  // namespace ssf::optimizer
