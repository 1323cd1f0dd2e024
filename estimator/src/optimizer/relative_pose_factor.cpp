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

bool RelativePoseFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const SE3 T_W_i = poseFromBlock(parameters[0]);
  const SE3 T_W_j = poseFromBlock(parameters[1]);
  const SE3 T_i_j = T_W_i.inverse() * T_W_j;
  const Vector6d error = (T_j_i_measured_ * T_i_j).log();
  Eigen::Map<Vector6d> r(residuals);
  r = sqrt_information_ * error;
  if (!jacobians) return true;

  const Matrix6d S_Jr_inv = sqrt_information_ * se3RightJacobianInverse(error);
  auto liftTranslation = [](Matrix6d J, const SE3& T_W_x) {
    // ξ = [R^T δp; δθ]: the translation columns see R^T.
    J.leftCols<3>() = J.leftCols<3>() * T_W_x.rotationMatrix().transpose();
    return J;
  };
  if (jacobians[0]) {
    Eigen::Map<Eigen::Matrix<double, 6, kPoseSize, Eigen::RowMajor>> J(jacobians[0]);
    J.setZero();
    J.leftCols<6>() = liftTranslation(-S_Jr_inv * T_i_j.inverse().adjoint(), T_W_i);
  }
  if (jacobians[1]) {
    Eigen::Map<Eigen::Matrix<double, 6, kPoseSize, Eigen::RowMajor>> J(jacobians[1]);
    J.setZero();
    J.leftCols<6>() = liftTranslation(S_Jr_inv, T_W_j);
  }
  return true;
}

}  // namespace ssf::optimizer
