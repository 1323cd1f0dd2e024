#include "ssf/estimator/msckf_relative_pose_update.h"

#include <Eigen/Cholesky>

#include "ssf/core/so3.h"

namespace ssf {

RelativePoseJacobian relativePoseJacobian(const SE3& T_W_Bi, const SE3& T_W_Bj, const SE3& T_lin_i, const SE3& T_lin_j,
                                          const SE3& T_meas) {
  RelativePoseJacobian out;
  const Eigen::Matrix3d Rm_t = T_meas.rotationMatrix().transpose();
  const Eigen::Matrix3d Ri_t = T_W_Bi.rotationMatrix().transpose();
  const Eigen::Vector3d d = T_W_Bj.translation() - T_W_Bi.translation();
  out.r.head<3>() = Rm_t * (Ri_t * d - T_meas.translation());
  out.r.tail<3>() = so3::log(Eigen::Matrix3d(Rm_t * Ri_t * T_W_Bj.rotationMatrix()));

  const Eigen::Matrix3d Rli_t = T_lin_i.rotationMatrix().transpose();
  const Eigen::Matrix3d Rlj = T_lin_j.rotationMatrix();
  const Eigen::Vector3d d_lin = T_lin_j.translation() - T_lin_i.translation();
  const Eigen::Matrix3d Jr_inv = so3::rightJacobianInverse(out.r.tail<3>());
  out.d_prev.setZero();
  out.d_curr.setZero();
  out.d_prev.block<3, 3>(0, 0) = Rm_t * so3::hat(Rli_t * d_lin);
  out.d_prev.block<3, 3>(0, 3) = -Rm_t * Rli_t;
  out.d_prev.block<3, 3>(3, 0) = -Jr_inv * Rlj.transpose() * Rli_t.transpose();
  out.d_curr.block<3, 3>(0, 3) = Rm_t * Rli_t;
  out.d_curr.block<3, 3>(3, 0) = Jr_inv;
  return out;
}

namespace {

int cloneAt(const MsckfState& state, TimestampNs t_cam_ns) {
  for (std::size_t i = 0; i < state.clones.size(); ++i) {
    if (state.clones[i].t_cam_ns == t_cam_ns) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace

RelativePoseUpdateResult updateRelativePose(MsckfState& state, TimestampNs t_prev_ns, TimestampNs t_curr_ns,
                                            const SE3& T_meas, const Vector6d& variance, bool first_estimate,
                                            const MsckfRelativePoseOptions& options, ChiSquareGate& gate) {
  RelativePoseUpdateResult result;
  const int i = cloneAt(state, t_prev_ns);
  const int j = cloneAt(state, t_curr_ns);
  if (i < 0 || j < 0 || i == j) return result;
  const Vector6d R_diag = options.variance_scale * variance;
  if (!T_meas.translation().allFinite() || !T_meas.rotation().coeffs().allFinite() || !R_diag.allFinite() ||
      !(R_diag.minCoeff() > 0.0)) {
    result.outcome = RelativePoseOutcome::kInvalid;
    return result;
  }
  const PoseClone& ci = state.clones[static_cast<std::size_t>(i)];
  const PoseClone& cj = state.clones[static_cast<std::size_t>(j)];
  const SE3 T_i(ci.q_W_B, ci.p_W_B), T_j(cj.q_W_B, cj.p_W_B);
  const SE3 L_i = first_estimate ? SE3(ci.q_W_B_fej, ci.p_W_B_fej) : T_i;
  const SE3 L_j = first_estimate ? SE3(cj.q_W_B_fej, cj.p_W_B_fej) : T_j;
  const RelativePoseJacobian J = relativePoseJacobian(T_i, T_j, L_i, L_j, T_meas);

  // The EKF residual is z - h(x̂): the error transform's log with the sign flipped.
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(6, state.dim());
  H.middleCols<6>(state.cloneIndex(static_cast<std::size_t>(i))) = -J.d_prev;
  H.middleCols<6>(state.cloneIndex(static_cast<std::size_t>(j))) = -J.d_curr;
  const Eigen::VectorXd r = J.r;
  const Eigen::MatrixXd R = R_diag.asDiagonal();

  Eigen::MatrixXd S = H * state.P * H.transpose() + R;
  const Eigen::LLT<Eigen::MatrixXd> llt(S);
  if (llt.info() != Eigen::Success) {
    result.outcome = RelativePoseOutcome::kInvalid;
    return result;
  }
  result.mahalanobis = r.dot(llt.solve(r));
  if (options.chi2_gating && !(result.mahalanobis < options.chi2_multiplier * gate.threshold(6))) {
    result.outcome = RelativePoseOutcome::kRejectedGate;
    return result;
  }
  result.outcome = ekfUpdate(state, H, r, R) ? RelativePoseOutcome::kApplied : RelativePoseOutcome::kInvalid;
  return result;
}

}  // namespace ssf
