#include "ssf/estimator/optimizer/imu_factor.h"

#include <stdexcept>

#include "ssf/estimator/imu.h"
#include "ssf/core/so3.h"

namespace ssf::optimizer {

namespace {
using Index = PreintegrationIndex;
using Residual = Eigen::Matrix<double, kPreintegrationDim, 1>;

// Everything the residual and its Jacobians share, computed once per Evaluate.
struct ImuFactorTerms {
  Eigen::Matrix3d R_i_T;      // R_iᵀ
  Eigen::Matrix3d R_j;
  Eigen::Matrix3d E;          // ΔR(bg_i)ᵀ R_iᵀ R_j
  Eigen::Vector3d dbg;        // bg_i - b̄g
  Eigen::Vector3d dv_world;   // v_j - v_i - g Δt
  Eigen::Vector3d dp_world;   // p_j - p_i - v_i Δt - ½ g Δt²
  Residual r;
};

ImuFactorTerms computeTerms(const ImuPreintegration& pre, const double* pose_i, const double* sb_i,
                            const double* pose_j, const double* sb_j) {
  const Eigen::Map<const Eigen::Vector3d> p_i(pose_i), p_j(pose_j);
  const Eigen::Map<const Eigen::Quaterniond> q_i(pose_i + 3), q_j(pose_j + 3);
  const Eigen::Map<const Eigen::Vector3d> v_i(sb_i), bg_i(sb_i + 3), ba_i(sb_i + 6);
  const Eigen::Map<const Eigen::Vector3d> v_j(sb_j), bg_j(sb_j + 3), ba_j(sb_j + 6);
  const double T = pre.deltaTime();

  ImuFactorTerms t;
  t.R_i_T = q_i.normalized().toRotationMatrix().transpose();
  t.R_j = q_j.normalized().toRotationMatrix();
  t.dbg = bg_i - pre.linearizationGyroBias();
  const Eigen::Matrix3d dR = pre.correctedDeltaRotation(bg_i).toRotationMatrix();
  t.E = dR.transpose() * t.R_i_T * t.R_j;
  t.dv_world = v_j - v_i - kGravityW * T;
  t.dp_world = p_j - p_i - v_i * T - 0.5 * kGravityW * T * T;

  t.r.segment<3>(Index::kRotation) = so3::log(t.E);
  t.r.segment<3>(Index::kVelocity) = t.R_i_T * t.dv_world - pre.correctedDeltaVelocity(bg_i, ba_i);
  t.r.segment<3>(Index::kPosition) = t.R_i_T * t.dp_world - pre.correctedDeltaPosition(bg_i, ba_i);
  t.r.segment<3>(Index::kGyroBias) = bg_j - bg_i;
  t.r.segment<3>(Index::kAccelBias) = ba_j - ba_i;
  return t;
}
}  // namespace

ImuFactor::ImuFactor(std::shared_ptr<const ImuPreintegration> preintegration)
    : preintegration_(std::move(preintegration)) {
  if (!preintegration_ || preintegration_->stepCount() == 0)
    throw std::invalid_argument("ImuFactor: empty preintegration");
  sqrt_information_ = preintegration_->sqrtInformation();
}

Eigen::Matrix<double, kPreintegrationDim, 1> ImuFactor::rawResidual(const double* pose_i, const double* speedbias_i,
                                                                    const double* pose_j,
                                                                    const double* speedbias_j) const {
  return computeTerms(*preintegration_, pose_i, speedbias_i, pose_j, speedbias_j).r;
}

bool ImuFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const ImuPreintegration& pre = *preintegration_;
  const ImuFactorTerms t = computeTerms(pre, parameters[0], parameters[1], parameters[2], parameters[3]);
  Eigen::Map<Residual> r_out(residuals);
  r_out = sqrt_information_ * t.r;
  if (!jacobians) return true;

  const double T = pre.deltaTime();
  const Eigen::Matrix3d Jr_inv = so3::rightJacobianInverse(t.r.segment<3>(Index::kRotation));
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();

  if (jacobians[0]) {  // pose_i: [δp_i, δθ_i]
    Eigen::Matrix<double, kPreintegrationDim, 6> J = Eigen::Matrix<double, kPreintegrationDim, 6>::Zero();
    J.block<3, 3>(Index::kRotation, 3) = -Jr_inv * t.R_j.transpose() * t.R_i_T.transpose();
    J.block<3, 3>(Index::kVelocity, 3) = so3::hat(t.R_i_T * t.dv_world);
    J.block<3, 3>(Index::kPosition, 0) = -t.R_i_T;
    J.block<3, 3>(Index::kPosition, 3) = so3::hat(t.R_i_T * t.dp_world);
    Eigen::Map<Eigen::Matrix<double, kPreintegrationDim, kPoseSize, Eigen::RowMajor>> out(jacobians[0]);
    out.leftCols<6>() = sqrt_information_ * J;
    out.col(6).setZero();
  }
  if (jacobians[1]) {  // speedbias_i: [v_i, bg_i, ba_i]
    Eigen::Matrix<double, kPreintegrationDim, kSpeedBiasSize> J =
        Eigen::Matrix<double, kPreintegrationDim, kSpeedBiasSize>::Zero();
    const Eigen::Matrix3d& dR_dbg = pre.dRotation_dGyroBias();
    J.block<3, 3>(Index::kRotation, 3) =
        -Jr_inv * t.E.transpose() * so3::rightJacobian(dR_dbg * t.dbg) * dR_dbg;
    J.block<3, 3>(Index::kVelocity, 0) = -t.R_i_T;
    J.block<3, 3>(Index::kVelocity, 3) = -pre.dVelocity_dGyroBias();
    J.block<3, 3>(Index::kVelocity, 6) = -pre.dVelocity_dAccelBias();
    J.block<3, 3>(Index::kPosition, 0) = -T * t.R_i_T;
    J.block<3, 3>(Index::kPosition, 3) = -pre.dPosition_dGyroBias();
    J.block<3, 3>(Index::kPosition, 6) = -pre.dPosition_dAccelBias();
    J.block<3, 3>(Index::kGyroBias, 3) = -I;
    J.block<3, 3>(Index::kAccelBias, 6) = -I;
    Eigen::Map<Eigen::Matrix<double, kPreintegrationDim, kSpeedBiasSize, Eigen::RowMajor>> out(jacobians[1]);
    out = sqrt_information_ * J;
  }
  if (jacobians[2]) {  // pose_j
    Eigen::Matrix<double, kPreintegrationDim, 6> J = Eigen::Matrix<double, kPreintegrationDim, 6>::Zero();
    J.block<3, 3>(Index::kRotation, 3) = Jr_inv;
    J.block<3, 3>(Index::kPosition, 0) = t.R_i_T;
    Eigen::Map<Eigen::Matrix<double, kPreintegrationDim, kPoseSize, Eigen::RowMajor>> out(jacobians[2]);
    out.leftCols<6>() = sqrt_information_ * J;
    out.col(6).setZero();
  }
  if (jacobians[3]) {  // speedbias_j
    Eigen::Matrix<double, kPreintegrationDim, kSpeedBiasSize> J =
        Eigen::Matrix<double, kPreintegrationDim, kSpeedBiasSize>::Zero();
    J.block<3, 3>(Index::kVelocity, 0) = t.R_i_T;
    J.block<3, 3>(Index::kGyroBias, 3) = I;
    J.block<3, 3>(Index::kAccelBias, 6) = I;
    Eigen::Map<Eigen::Matrix<double, kPreintegrationDim, kSpeedBiasSize, Eigen::RowMajor>> out(jacobians[3]);
    out = sqrt_information_ * J;
  }
  return true;
}

}  // namespace ssf::optimizer
