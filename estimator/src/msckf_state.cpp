#include "ssf/estimator/msckf_state.h"

#include "ssf/core/so3.h"

namespace ssf {

void applyFirstEstimateTransition(const ImuState& x0, const ImuState& x1, ImuTransition* Phi) {
  using I = ImuErrorIndex;
  const double T = nsToSeconds(x1.t_ns - x0.t_ns);
  const Eigen::Matrix3d R0 = x0.q_W_B.toRotationMatrix();
  Phi->block<3, 3>(I::kTheta, I::kTheta) = x1.q_W_B.toRotationMatrix().transpose() * R0;
  Phi->block<3, 3>(I::kPosition, I::kTheta) = -so3::hat(x1.p_W_B - x0.p_W_B - x0.v_W * T - 0.5 * kGravityW * T * T) * R0;
  Phi->block<3, 3>(I::kVelocity, I::kTheta) = -so3::hat(x1.v_W - x0.v_W - kGravityW * T) * R0;
}

MsckfState::MsckfState(const ImuState& imu_state, const MsckfOptions& options, double variance_scale)
    : imu(imu_state),
      T_B_C(options.T_B_C),
      td_s(nsToSeconds(options.time_offset_ns)),
      estimate_extrinsic_(options.estimate_extrinsic),
      estimate_time_offset_(options.estimate_time_offset) {
  using I = ImuErrorIndex;
  const MsckfInitialStd& s = options.initial_std;
  P = Eigen::MatrixXd::Zero(dim(), dim());
  // Attitude: roll/pitch and yaw are world-frame notions; the error is in the body frame.
  const Eigen::Matrix3d R = imu.q_W_B.toRotationMatrix();
  const Eigen::Vector3d world_var(s.attitude_rad * s.attitude_rad, s.attitude_rad * s.attitude_rad, s.yaw_rad * s.yaw_rad);
  P.block<3, 3>(I::kTheta, I::kTheta) = R.transpose() * world_var.asDiagonal() * R;
  P.block<3, 3>(I::kPosition, I::kPosition).diagonal().setConstant(s.position_m * s.position_m);
  P.block<3, 3>(I::kVelocity, I::kVelocity).diagonal().setConstant(s.velocity_mps * s.velocity_mps);
  P.block<3, 3>(I::kGyroBias, I::kGyroBias).diagonal().setConstant(s.gyro_bias_radps * s.gyro_bias_radps);
  P.block<3, 3>(I::kAccelBias, I::kAccelBias).diagonal().setConstant(s.accel_bias_mps2 * s.accel_bias_mps2);
  if (estimate_extrinsic_) {
    const int e = extrinsicIndex();
    P.block<3, 3>(e, e).diagonal().setConstant(s.extrinsic_rotation_rad * s.extrinsic_rotation_rad);
    P.block<3, 3>(e + 3, e + 3).diagonal().setConstant(s.extrinsic_position_m * s.extrinsic_position_m);
  }
  if (estimate_time_offset_) P(timeOffsetIndex(), timeOffsetIndex()) = s.time_offset_s * s.time_offset_s;
  P *= variance_scale;
}

void MsckfState::propagateCovariance(const ImuTransition& Phi, const ImuCovariance& Qd) {
  const int n = dim();
  const int rest = n - kImuErrorDim;
  P.topLeftCorner<kImuErrorDim, kImuErrorDim>() = Phi * P.topLeftCorner<kImuErrorDim, kImuErrorDim>() * Phi.transpose() + Qd;
  if (rest > 0) {
    P.topRightCorner(kImuErrorDim, rest) = Phi * P.topRightCorner(kImuErrorDim, rest);
    P.bottomLeftCorner(rest, kImuErrorDim) = P.topRightCorner(kImuErrorDim, rest).transpose();
  }
  P.topLeftCorner<kImuErrorDim, kImuErrorDim>() =
      0.5 * (P.topLeftCorner<kImuErrorDim, kImuErrorDim>() + P.topLeftCorner<kImuErrorDim, kImuErrorDim>().transpose()).eval();
}

void MsckfState::augmentClone(TimestampNs t_cam_ns, const Eigen::Vector3d& omega_B) {
  using I = ImuErrorIndex;
  const int n = dim();
  // Jacobian of the new clone's error with respect to the current error state.
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(kCloneDim, n);
  J.block<3, 3>(0, I::kTheta).setIdentity();
  J.block<3, 3>(3, I::kPosition).setIdentity();
  if (estimate_time_offset_) {
    J.block<3, 1>(0, timeOffsetIndex()) = omega_B;
    J.block<3, 1>(3, timeOffsetIndex()) = imu.v_W;
  }
  const Eigen::MatrixXd JP = J * P;
  Eigen::MatrixXd augmented(n + kCloneDim, n + kCloneDim);
  augmented.topLeftCorner(n, n) = P;
  augmented.topRightCorner(n, kCloneDim) = JP.transpose();
  augmented.bottomLeftCorner(kCloneDim, n) = JP;
  augmented.bottomRightCorner(kCloneDim, kCloneDim) = JP * J.transpose();
  P = std::move(augmented);

  PoseClone clone;
  clone.t_cam_ns = t_cam_ns;
  clone.q_W_B = clone.q_W_B_fej = imu.q_W_B;
  clone.p_W_B = clone.p_W_B_fej = imu.p_W_B;
  clones.push_back(clone);
}

void MsckfState::marginalizeClone(std::size_t i) {
  const int n = dim();
  const int start = cloneIndex(i);
  const int after = n - start - kCloneDim;
  Eigen::MatrixXd reduced(n - kCloneDim, n - kCloneDim);
  reduced.topLeftCorner(start, start) = P.topLeftCorner(start, start);
  reduced.topRightCorner(start, after) = P.topRightCorner(start, after);
  reduced.bottomLeftCorner(after, start) = P.bottomLeftCorner(after, start);
  reduced.bottomRightCorner(after, after) = P.bottomRightCorner(after, after);
  P = std::move(reduced);
  clones.erase(clones.begin() + static_cast<std::ptrdiff_t>(i));
}

void MsckfState::correct(const Eigen::VectorXd& dx) {
  imu = boxPlus(imu, dx.head<kImuErrorDim>());
  if (estimate_extrinsic_) {
    const int e = extrinsicIndex();
    T_B_C = SE3(T_B_C.rotation() * so3::expQuat(dx.segment<3>(e)), T_B_C.translation() + dx.segment<3>(e + 3));
  }
  if (estimate_time_offset_) td_s += dx(timeOffsetIndex());
  for (std::size_t i = 0; i < clones.size(); ++i) {
    const int c = cloneIndex(i);
    clones[i].q_W_B = (clones[i].q_W_B * so3::expQuat(dx.segment<3>(c))).normalized();
    clones[i].p_W_B += dx.segment<3>(c + 3);
  }
}

SE3 MsckfState::cameraPose(std::size_t i, bool first_estimate) const {
  const PoseClone& c = clones[i];
  const SE3 T_W_B = first_estimate ? SE3(c.q_W_B_fej, c.p_W_B_fej) : SE3(c.q_W_B, c.p_W_B);
  return T_W_B * T_B_C;
}

}  // namespace ssf
