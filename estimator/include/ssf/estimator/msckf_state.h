#pragma once
// The MSCKF state: the IMU state, optional camera-IMU extrinsic and time offset,
// and a sliding window of cloned body poses, with one dense covariance.
//
// Error-state layout (columns of P):
//   [0, 15)            IMU: [dtheta, dp, dv, dbg, dba] (imu_state.h; rotation error on the right)
//   [15, 21)           extrinsic, when estimated: R_B_C = R̂_B_C Exp(dtheta_c), p_B_C = p̂_B_C + dp_c
//   next 1             time offset td, when estimated: td = td̂ + dtd [s]
//   then 6 per clone   oldest first: R_W_Bi = R̂_W_Bi Exp(dtheta_i), p_W_Bi = p̂_W_Bi + dp_i
//
// Each clone keeps its first estimate (the value when it was cloned) as the
// linearization point for first-estimate Jacobians (FEJ).
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "ssf/estimator/imu_propagation.h"
#include "ssf/estimator/imu_state.h"
#include "ssf/estimator/msckf_options.h"
#include "ssf/core/se3.h"
#include "ssf/core/time.h"

namespace ssf {

struct PoseClone {
  TimestampNs t_cam_ns = 0;                                    ///< camera timestamp of the frame [ns]
  Eigen::Quaterniond q_W_B = Eigen::Quaterniond::Identity();   ///< current estimate, body -> world
  Eigen::Vector3d p_W_B = Eigen::Vector3d::Zero();             ///< current estimate [m]
  Eigen::Quaterniond q_W_B_fej = Eigen::Quaterniond::Identity();  ///< first estimate (FEJ)
  Eigen::Vector3d p_W_B_fej = Eigen::Vector3d::Zero();            ///< first estimate (FEJ) [m]
};

/// First-estimate version of the IMU transition over one interval [t0, t1] (OpenVINS's
/// FEJ idea in this project's right-error form). The attitude columns of the exact
/// transition are closed-form in the states at both ends:
///   Phi_thth = R1^T R0,  Phi_pth = -[p1 - p0 - v0 T - g T^2/2]x R0,  Phi_vth = -[v1 - v0 - g T]x R0,
/// evaluated with the start's first estimate (x0 = the propagated state before the
/// update at t0) and the end's current estimate, so the unobservable yaw/position
/// directions propagate exactly as the measurement Jacobians see them. The other
/// columns of `Phi` are kept.
void applyFirstEstimateTransition(const ImuState& start_first_estimate, const ImuState& end, ImuTransition* Phi);

class MsckfState {
 public:
  static constexpr int kCloneDim = 6;
  static constexpr int kExtrinsicDim = 6;

  MsckfState() = default;
  /// IMU state at its own time, extrinsic and td from the options, covariance from
  /// options.initial_std scaled by `variance_scale`.
  MsckfState(const ImuState& imu_state, const MsckfOptions& options, double variance_scale = 1.0);

  ImuState imu;                     ///< IMU state at imu.t_ns (IMU clock)
  SE3 T_B_C;                        ///< camera -> body
  double td_s = 0.0;                ///< t_imu = t_cam + td [s]
  std::vector<PoseClone> clones;    ///< oldest first
  Eigen::MatrixXd P;                ///< covariance of the error state (layout above)

  bool estimatesExtrinsic() const { return estimate_extrinsic_; }
  bool estimatesTimeOffset() const { return estimate_time_offset_; }
  int extrinsicIndex() const { return estimate_extrinsic_ ? kImuErrorDim : -1; }  ///< -1 when not estimated
  int timeOffsetIndex() const { return estimate_time_offset_ ? kImuErrorDim + (estimate_extrinsic_ ? kExtrinsicDim : 0) : -1; }
  int firstCloneIndex() const { return kImuErrorDim + (estimate_extrinsic_ ? kExtrinsicDim : 0) + (estimate_time_offset_ ? 1 : 0); }
  int cloneIndex(std::size_t i) const { return firstCloneIndex() + kCloneDim * static_cast<int>(i); }
  int dim() const { return cloneIndex(clones.size()); }

  /// P_II <- Phi P_II Phi^T + Qd, P_IX <- Phi P_IX for the IMU block I and the rest X.
  void propagateCovariance(const ImuTransition& Phi, const ImuCovariance& Qd);

  /// Stochastic cloning of the current IMU pose as the pose at camera time t_cam_ns.
  /// When td is estimated the clone depends on it: the pose at t_cam + td moves by
  /// (omega_B dtd, v_W dtd), so its Jacobian gets [omega_B; v_W] in the td column.
  /// `omega_B` is the bias-corrected angular rate at the clone time [rad/s].
  void augmentClone(TimestampNs t_cam_ns, const Eigen::Vector3d& omega_B);

  /// Removes clone i and its rows/columns of P (marginalization of a Gaussian).
  void marginalizeClone(std::size_t i);

  /// Applies an error-state correction dx (size dim()).
  void correct(const Eigen::VectorXd& dx);

  /// Camera pose of clone i, from the current estimate or the first estimate.
  SE3 cameraPose(std::size_t i, bool first_estimate = false) const;

 private:
  bool estimate_extrinsic_ = false;
  bool estimate_time_offset_ = false;
};

}  // namespace ssf
