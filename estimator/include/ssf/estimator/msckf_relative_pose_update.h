#pragma once
// The learned relative-pose measurement as an MSCKF update between two clones
// (`msckf-learned`, issue 9 item 6): the filter twin of the sliding window's learned
// residual, so filter and optimizer are each compared with and without the network.
//
// Measurement: T_meas ~ T_{B(i) B(j)} (relative_pose_measurement.h), clones i (frame
// k-1) and j (frame k). Error transform E = T_meas^-1 T_W_Bi^-1 T_W_Bj, residual the
// logarithm of E on SO(3) x R^3 in the measurement's variance order [rho; phi]:
//   rho = t(E) = R_m^T (R_i^T (p_j - p_i) - t_m)        [m]
//   phi = Log(R(E)) = Log(R_m^T R_i^T R_j)             [rad]
// (rho is E's translation, not SE(3)'s V(phi)^-1 t(E); the two differ at second order
// and this form is the network's translation error directly, as its variance is.)
// Clone errors as in msckf_state.h: R = R̂ Exp(dtheta), p = p̂ + dp, so
//   d rho/d theta_i = R_m^T [R_i^T (p_j - p_i)]x,  d rho/d p_i = -R_m^T R_i^T,  d rho/d p_j = R_m^T R_i^T,
//   d phi/d theta_i = -Jr^-1(phi) R_j^T R_i,      d phi/d theta_j = Jr^-1(phi).
// The measurement is invariant to a global translation and yaw, so it adds no
// information along the filter's unobservable directions (checked in the tests).
#include <cstddef>

#include <Eigen/Core>

#include "ssf/estimator/msckf_state.h"
#include "ssf/estimator/msckf_update.h"
#include "ssf/core/se3.h"

namespace ssf {

// MsckfRelativePoseOptions are in msckf_options.h (MsckfOptions::relative_pose).

/// Residual and Jacobians with respect to the two clones' errors, columns [dtheta, dp].
struct RelativePoseJacobian {
  Vector6d r;                                  ///< [rho; phi] (see above)
  Eigen::Matrix<double, 6, 6> d_prev;          ///< d r / d [theta_i, p_i]
  Eigen::Matrix<double, 6, 6> d_curr;          ///< d r / d [theta_j, p_j]
};

/// Residual at (T_W_Bi, T_W_Bj); Jacobians at the linearization poses (T_lin_i, T_lin_j),
/// which are the same poses unless first-estimate Jacobians are used.
RelativePoseJacobian relativePoseJacobian(const SE3& T_W_Bi, const SE3& T_W_Bj, const SE3& T_lin_i, const SE3& T_lin_j,
                                          const SE3& T_meas);

enum class RelativePoseOutcome {
  kApplied,        ///< the EKF update was applied
  kRejectedGate,   ///< failed the chi-square test
  kNoClones,       ///< one of the two frames has no clone in the window (missing, marginalized)
  kInvalid,        ///< non-finite measurement or non-positive variance, or S not positive definite
};

struct RelativePoseUpdateResult {
  RelativePoseOutcome outcome = RelativePoseOutcome::kNoClones;
  double mahalanobis = 0.0;  ///< r^T S^-1 r, when computed
};

/// EKF update of `state` with T_meas ~ T_{B(i) B(j)} between the clones at camera times
/// t_prev_ns and t_curr_ns, measurement noise diag(variance) (SE3 order [rho; phi]).
RelativePoseUpdateResult updateRelativePose(MsckfState& state, TimestampNs t_prev_ns, TimestampNs t_curr_ns,
                                            const SE3& T_meas, const Vector6d& variance, bool first_estimate,
                                            const MsckfRelativePoseOptions& options, ChiSquareGate& gate);

}  // namespace ssf
