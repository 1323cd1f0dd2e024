#include "ssf/evaluation/alignment.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/SVD>

namespace ssf::evaluation {

std::string toString(AlignmentMethod method) {
  switch (method) {
    case AlignmentMethod::kNone: return "none";
    case AlignmentMethod::kSe3: return "se3";
    case AlignmentMethod::kSim3: return "sim3";
    case AlignmentMethod::kPosYaw: return "posyaw";
  }
  return "none";
}

std::optional<AlignmentMethod> alignmentMethodFromString(const std::string& name) {
  if (name == "none") return AlignmentMethod::kNone;
  if (name == "se3") return AlignmentMethod::kSe3;
  if (name == "sim3") return AlignmentMethod::kSim3;
  if (name == "posyaw") return AlignmentMethod::kPosYaw;
  return std::nullopt;
}

SE3 Similarity::apply(const SE3& T_W_B) const {
  return SE3(Eigen::Matrix3d(R * T_W_B.rotationMatrix()), apply(T_W_B.translation()));
}

namespace {

Eigen::Vector3d mean(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& p : points) sum += p;
  return sum / static_cast<double>(points.size());
}

Eigen::Matrix3d rotationZ(double theta) {
  return Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

}  // namespace

Similarity umeyama(const std::vector<Eigen::Vector3d>& source, const std::vector<Eigen::Vector3d>& target,
                   bool with_scale) {
  if (source.size() != target.size() || source.size() < 2) {
    throw std::invalid_argument("umeyama: need two equally long point sets of at least 2 points");
  }
  const double n = static_cast<double>(source.size());
  const Eigen::Vector3d mu_source = mean(source);
  const Eigen::Vector3d mu_target = mean(target);
  // Umeyama eq. (36)-(42): Sigma = 1/n sum (y - mu_y)(x - mu_x)^T, sigma_x^2 = 1/n sum |x - mu_x|^2.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  double variance_source = 0.0;
  for (std::size_t i = 0; i < source.size(); ++i) {
    const Eigen::Vector3d x = source[i] - mu_source;
    covariance += (target[i] - mu_target) * x.transpose();
    variance_source += x.squaredNorm();
  }
  covariance /= n;
  variance_source /= n;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Vector3d s = Eigen::Vector3d::Ones();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) s(2) = -1.0;
  Similarity result;
  result.R = svd.matrixU() * s.asDiagonal() * svd.matrixV().transpose();
  result.scale = with_scale ? svd.singularValues().dot(s) / variance_source : 1.0;
  result.t = mu_target - result.scale * result.R * mu_source;
  return result;
}

Similarity alignPositionYaw(const std::vector<Eigen::Vector3d>& source, const std::vector<Eigen::Vector3d>& target) {
  if (source.size() != target.size() || source.empty()) {
    throw std::invalid_argument("alignPositionYaw: need two equally long, non-empty point sets");
  }
  const Eigen::Vector3d mu_source = mean(source);
  const Eigen::Vector3d mu_target = mean(target);
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < source.size(); ++i) C += (source[i] - mu_source) * (target[i] - mu_target).transpose();
  // trace(Rz C) = cos(theta) (C00 + C11) + sin(theta) (C01 - C10).
  const double a = C(0, 1) - C(1, 0);
  const double b = C(0, 0) + C(1, 1);
  Similarity result;
  result.R = (a == 0.0 && b == 0.0) ? Eigen::Matrix3d::Identity() : rotationZ(std::atan2(a, b));
  result.t = mu_target - result.R * mu_source;
  return result;
}

Similarity align(const std::vector<SE3>& ground_truth, const std::vector<SE3>& estimate, AlignmentMethod method,
                 std::size_t first_n) {
  if (ground_truth.size() != estimate.size() || ground_truth.empty()) {
    throw std::invalid_argument("align: need paired, non-empty pose lists");
  }
  if (method == AlignmentMethod::kNone) return {};
  const std::size_t n = (first_n == 0 || first_n > estimate.size()) ? estimate.size() : first_n;
  if (n == 1 && method != AlignmentMethod::kSim3) {
    // One pose: take the pose itself (rpg_trajectory_evaluation's single-frame alignment).
    Similarity result;
    const Eigen::Matrix3d R_full = ground_truth[0].rotationMatrix() * estimate[0].rotationMatrix().transpose();
    if (method == AlignmentMethod::kSe3) {
      result.R = R_full;
    } else {
      result.R = rotationZ(std::atan2(R_full(1, 0), R_full(0, 0)));
    }
    result.t = ground_truth[0].translation() - result.R * estimate[0].translation();
    return result;
  }
  if (n < 2) throw std::invalid_argument("align: sim3 needs at least 2 poses");
  std::vector<Eigen::Vector3d> source(n);
  std::vector<Eigen::Vector3d> target(n);
  for (std::size_t i = 0; i < n; ++i) {
    source[i] = estimate[i].translation();
    target[i] = ground_truth[i].translation();
  }
  if (method == AlignmentMethod::kPosYaw) return alignPositionYaw(source, target);
  return umeyama(source, target, method == AlignmentMethod::kSim3);
}

}  // namespace ssf::evaluation
