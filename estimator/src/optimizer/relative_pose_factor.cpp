#include "ssf/estimator/optimizer/relative_pose_factor.h"

#include "ssf/estimator/optimizer/se3_jacobian.h"

namespace ssf::optimizer {
namespace {

SE3 poseFromBlock(const double* x) {
  return SE3(Eigen::Quaterniond(Eigen::Map<const Eigen::Quaterniond>(x + 3)), Eigen::Vector3d(Eigen::Map<const Eigen::Vector3d>(x)));
}

}  // namespace

Matrix6d RelativePoseFactor::sqrtInformationFromVariance(const Vector6d& variance) {
  return variance.cwiseInverse().cwiseSqrt().asDiagonal();
}

bool evaluateRelativePose(const SE3& T_j_i_measured, const Matrix6d& sqrt_information, double const* pose_i,
                          double const* pose_j, double* residuals, double* jacobian_i, double* jacobian_j,
                          Matrix6d* S_Jr_inv_out, SE3* T_i_j_out) {
  const SE3 T_W_i = poseFromBlock(pose_i);
  const SE3 T_W_j = poseFromBlock(pose_j);
  const SE3 T_i_j = T_W_i.inverse() * T_W_j;
  const Vector6d error = (T_j_i_measured * T_i_j).log();
  Eigen::Map<Vector6d> r(residuals);
  r = sqrt_information * error;
  if (T_i_j_out) *T_i_j_out = T_i_j;
  if (!jacobian_i && !jacobian_j && !S_Jr_inv_out) return true;

  const Matrix6d S_Jr_inv = sqrt_information * se3RightJacobianInverse(error);
  if (S_Jr_inv_out) *S_Jr_inv_out = S_Jr_inv;
  auto liftTranslation = [](Matrix6d J, const SE3& T_W_x) {
    // ξ = [R^T δp; δθ]: the translation columns see R^T.
    J.leftCols<3>() = J.leftCols<3>() * T_W_x.rotationMatrix().transpose();
    return J;
  };
  if (jacobian_i) {
    Eigen::Map<Eigen::Matrix<double, 6, kPoseSize, Eigen::RowMajor>> J(jacobian_i);
    J.setZero();
    J.leftCols<6>() = liftTranslation(-S_Jr_inv * T_i_j.inverse().adjoint(), T_W_i);
  }
  if (jacobian_j) {
    Eigen::Map<Eigen::Matrix<double, 6, kPoseSize, Eigen::RowMajor>> J(jacobian_j);
    J.setZero();
    J.leftCols<6>() = liftTranslation(S_Jr_inv, T_W_j);
  }
  return true;
}

bool RelativePoseFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  return evaluateRelativePose(T_j_i_measured_, sqrt_information_, parameters[0], parameters[1], residuals,
                              jacobians ? jacobians[0] : nullptr, jacobians ? jacobians[1] : nullptr, nullptr, nullptr);
}

bool BiasedRelativePoseFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const Eigen::Vector3d bias = bias_gain_.cwiseProduct(Eigen::Map<const Eigen::Vector3d>(parameters[2]));
  const SE3 T_i_j_corrected(T_i_j_measured_.rotation(), T_i_j_measured_.translation() - bias);
  const bool bias_jacobian = jacobians && jacobians[2];
  Matrix6d S_Jr_inv;
  SE3 T_i_j;
  evaluateRelativePose(T_i_j_corrected.inverse(), sqrt_information_, parameters[0], parameters[1], residuals,
                       jacobians ? jacobians[0] : nullptr, jacobians ? jacobians[1] : nullptr,
                       bias_jacobian ? &S_Jr_inv : nullptr, bias_jacobian ? &T_i_j : nullptr);
  if (bias_jacobian) {
    Eigen::Map<Eigen::Matrix<double, 6, 3, Eigen::RowMajor>> J(jacobians[2]);
    J = S_Jr_inv.leftCols<3>() * T_i_j.rotationMatrix().transpose() * bias_gain_.asDiagonal();
  }
  return true;
}

}  // namespace ssf::optimizer
