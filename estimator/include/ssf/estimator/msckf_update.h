#pragma once
// The MSCKF visual update, one concern per function so each can be tested:
//   measurement model and its Jacobians -> per-feature stacking -> left-nullspace
//   projection of H_f (Givens) -> chi-square gate -> stacking of all features ->
//   QR compression when rows > state size -> EKF update.
//
// Measurement of a point p_W in clone i (normalized coordinates):
//   p_B = R_W_B^T (p_W - p_W_B),   p_C = R_B_C^T (p_B - p_B_C),   z = [x/z, y/z] + n
// Errors as in msckf_state.h (right rotation errors), so
//   dp_C/dtheta_i = R_B_C^T [p_B]x,  dp_C/dp_i = -R_B_C^T R_W_B^T,  dp_C/dp_W = R_B_C^T R_W_B^T,
//   dp_C/dtheta_c = [p_C]x,          dp_C/dp_c = -R_B_C^T.
// td enters through the clones (their cloning Jacobian), not here.
#include <cstdint>
#include <map>
#include <vector>

#include <Eigen/Core>

#include "ssf/estimator/msckf_state.h"
#include "ssf/core/se3.h"

namespace ssf {

/// Jacobians of one projection with respect to the clone pose, the point and the extrinsic.
struct ProjectionJacobians {
  Eigen::Matrix<double, 2, 3> d_theta_clone;
  Eigen::Matrix<double, 2, 3> d_p_clone;
  Eigen::Matrix<double, 2, 3> d_point;
  Eigen::Matrix<double, 2, 3> d_theta_extrinsic;
  Eigen::Matrix<double, 2, 3> d_p_extrinsic;
};

/// Projects p_W into the camera of body pose T_W_B; returns false when the point is
/// not in front of the camera. Fills `jacobians` when given.
bool projectPoint(const SE3& T_W_B, const SE3& T_B_C, const Eigen::Vector3d& p_W, Eigen::Vector2d* xy,
                  ProjectionJacobians* jacobians = nullptr);

/// The observations of one feature track: clone camera time -> normalized coordinates.
struct FeatureTrack {
  std::uint64_t id = 0;
  std::map<TimestampNs, Eigen::Vector2d> observations;
};

/// Stacked residual and Jacobians of one feature (2 rows per observation).
struct FeatureJacobian {
  Eigen::VectorXd r;     ///< z - h(x̂, p̂_W)
  Eigen::MatrixXd H_x;   ///< d h / d error state (rows x state dim)
  Eigen::MatrixXd H_f;   ///< d h / d p_W (rows x 3)
};

/// Builds the feature's residual and Jacobians over every clone that observed it.
/// With `first_estimate`, Jacobians use the clones' first estimates; residuals always
/// use the current estimate. Returns false when fewer than 2 clones observe it or the
/// point falls behind a camera.
bool featureJacobian(const MsckfState& state, const FeatureTrack& track, const Eigen::Vector3d& p_W,
                     bool first_estimate, FeatureJacobian* out);

/// Left-nullspace projection by Givens rotations: on return H_x and r hold N^T H_x and
/// N^T r (rows - 3 rows), where N spans the left nullspace of H_f (N^T H_f = 0, N^T N = I),
/// so isotropic noise stays isotropic. H_f is overwritten.
void projectLeftNullspace(Eigen::MatrixXd& H_f, Eigen::MatrixXd& H_x, Eigen::VectorXd& r);

/// Mahalanobis distance r^T (H P H^T + sigma2 I)^-1 r.
double mahalanobisDistance(const Eigen::MatrixXd& H, const Eigen::VectorXd& r, const Eigen::MatrixXd& P, double sigma2);

/// Chi-square thresholds by degrees of freedom, computed once.
class ChiSquareGate {
 public:
  explicit ChiSquareGate(double confidence = 0.95) : confidence_(confidence) {}
  double threshold(int dof);

 private:
  double confidence_;
  std::vector<double> table_;
};

/// When H has more rows than columns, replaces (H, r) by (R, Q1^T r) from H = Q R,
/// which carries the same information with dim rows. Noise stays isotropic.
void compressMeasurement(Eigen::MatrixXd& H, Eigen::VectorXd& r);

/// EKF update with isotropic measurement noise sigma2: K = P H^T S^-1, x (+)= K r,
/// P <- P - K S K^T, symmetrized. Returns false (and leaves
/// the state unchanged) when S is not positive definite.
bool ekfUpdate(MsckfState& state, const Eigen::MatrixXd& H, const Eigen::VectorXd& r, double sigma2);

/// The same with a full measurement noise covariance R (rows x rows), e.g. the
/// learned relative-pose measurement's per-axis variances.
bool ekfUpdate(MsckfState& state, const Eigen::MatrixXd& H, const Eigen::VectorXd& r, const Eigen::MatrixXd& R);

}  // namespace ssf
