#include "ssf/estimator/triangulation.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace ssf {
namespace {

// Sum of squared reprojection errors of the inverse-depth point in every view.
// T_Ci_A: anchor camera -> camera i.
double cost(const std::vector<SE3>& T_Ci_A, const std::vector<CameraObservation>& views, const Eigen::Vector3d& abr) {
  double sum = 0.0;
  for (std::size_t i = 0; i < views.size(); ++i) {
    const Eigen::Vector3d h = T_Ci_A[i].rotation() * Eigen::Vector3d(abr.x(), abr.y(), 1.0) + abr.z() * T_Ci_A[i].translation();
    if (h.z() <= 0.0) return std::numeric_limits<double>::infinity();
    sum += (views[i].xy - h.head<2>() / h.z()).squaredNorm();
  }
  return sum;
}

}  // namespace

std::string toString(TriangulationStatus status) {
  switch (status) {
    case TriangulationStatus::kOk: return "ok";
    case TriangulationStatus::kTooFewViews: return "too few views";
    case TriangulationStatus::kIllConditioned: return "ill-conditioned (small parallax)";
    case TriangulationStatus::kBadDepth: return "depth out of range";
    case TriangulationStatus::kNotConverged: return "not converged";
    case TriangulationStatus::kLargeResidual: return "large reprojection residual";
  }
  return "unknown";
}

TriangulationResult triangulate(const std::vector<CameraObservation>& views, const TriangulationOptions& options) {
  TriangulationResult result;
  if (views.size() < 2) return result;

  // Linear initialization in the anchor frame (better conditioned than W far from the origin).
  const SE3 T_A_W = views.front().T_W_C.inverse();
  std::vector<SE3> T_Ci_A(views.size());
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < views.size(); ++i) {
    const SE3 T_A_Ci = T_A_W * views[i].T_W_C;
    T_Ci_A[i] = T_A_Ci.inverse();
    const Eigen::Vector3d b = (T_A_Ci.rotation() * views[i].xy.homogeneous()).normalized();
    const Eigen::Matrix3d projector = Eigen::Matrix3d::Identity() - b * b.transpose();
    A += projector;
    rhs += projector * T_A_Ci.translation();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(A);
  const Eigen::Vector3d ev = eig.eigenvalues();
  result.condition = ev(0) > 0.0 ? ev(2) / ev(0) : std::numeric_limits<double>::infinity();
  if (!(result.condition < options.max_condition)) {
    result.status = TriangulationStatus::kIllConditioned;
    return result;
  }
  const Eigen::Vector3d p_A0 = A.ldlt().solve(rhs);
  if (!(p_A0.z() > options.min_depth_m) || !(p_A0.z() < options.max_depth_m)) {
    result.status = TriangulationStatus::kBadDepth;
    return result;
  }

  // Levenberg-Marquardt on (alpha, beta, rho).
  Eigen::Vector3d abr(p_A0.x() / p_A0.z(), p_A0.y() / p_A0.z(), 1.0 / p_A0.z());
  double current = cost(T_Ci_A, views, abr);
  double lambda = 1e-3;
  bool converged = false;
  for (int it = 0; it < options.max_iterations; ++it) {
    result.iterations = it + 1;
    Eigen::Matrix3d JtJ = Eigen::Matrix3d::Zero();
    Eigen::Vector3d Jtr = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < views.size(); ++i) {
      const Eigen::Matrix3d R = T_Ci_A[i].rotationMatrix();
      const Eigen::Vector3d& t = T_Ci_A[i].translation();
      const Eigen::Vector3d h = R * Eigen::Vector3d(abr.x(), abr.y(), 1.0) + abr.z() * t;
      Eigen::Matrix<double, 2, 3> dproj;
      dproj << 1.0 / h.z(), 0.0, -h.x() / (h.z() * h.z()), 0.0, 1.0 / h.z(), -h.y() / (h.z() * h.z());
      Eigen::Matrix3d dh;
      dh << R.col(0), R.col(1), t;
      const Eigen::Matrix<double, 2, 3> J = dproj * dh;
      const Eigen::Vector2d r = views[i].xy - h.head<2>() / h.z();
      JtJ += J.transpose() * J;
      Jtr += J.transpose() * r;
    }
    bool accepted = false;
    for (int attempt = 0; attempt < 10 && !accepted; ++attempt) {
      Eigen::Matrix3d damped = JtJ;
      damped.diagonal() *= (1.0 + lambda);
      const Eigen::Vector3d step = damped.ldlt().solve(Jtr);
      const Eigen::Vector3d candidate = abr + step;
      const double next = cost(T_Ci_A, views, candidate);
      if (std::isfinite(next) && next <= current) {
        accepted = true;
        abr = candidate;
        current = next;
        lambda = std::max(1e-10, lambda / 10.0);
        if (step.norm() < options.convergence_step) converged = true;
      } else {
        lambda *= 10.0;
      }
    }
    if (!accepted || converged) {
      converged = true;  // no descent possible: at the minimum to numerical precision
      break;
    }
  }
  if (!(abr.z() > 0.0) || !std::isfinite(current)) {
    result.status = TriangulationStatus::kNotConverged;
    return result;
  }
  const Eigen::Vector3d p_A = Eigen::Vector3d(abr.x(), abr.y(), 1.0) / abr.z();
  result.p_W = views.front().T_W_C * p_A;
  result.rms_residual = std::sqrt(current / static_cast<double>(views.size()));
  for (const CameraObservation& view : views) {
    const double depth = (view.T_W_C.inverse() * result.p_W).z();
    if (!(depth > options.min_depth_m) || !(depth < options.max_depth_m)) {
      result.status = TriangulationStatus::kBadDepth;
      return result;
    }
  }
  result.status = result.rms_residual <= options.max_rms_residual ? TriangulationStatus::kOk
                                                                  : TriangulationStatus::kLargeResidual;
  return result;
}

}  // namespace ssf
