#include "ssf/estimator/msckf_health.h"

#include <cmath>

#include <Eigen/Cholesky>

namespace ssf {
namespace {

bool finite(const ImuState& s) {
  return s.q_W_B.coeffs().allFinite() && s.p_W_B.allFinite() && s.v_W.allFinite() && s.gyro_bias.allFinite() &&
         s.accel_bias.allFinite();
}

double maxStd(const Eigen::MatrixXd& P, int start) {
  return std::sqrt(P.diagonal().segment<3>(start).maxCoeff());
}

}  // namespace

std::optional<std::string> checkFilterHealth(const MsckfState& state, const MsckfDivergenceOptions& limits) {
  using I = ImuErrorIndex;
  if (!finite(state.imu) || !state.T_B_C.rotation().coeffs().allFinite() || !state.T_B_C.translation().allFinite() ||
      !std::isfinite(state.td_s)) {
    return "non-finite state";
  }
  for (const PoseClone& c : state.clones) {
    if (!c.q_W_B.coeffs().allFinite() || !c.p_W_B.allFinite()) return "non-finite clone";
  }
  if (!state.P.allFinite()) return "non-finite covariance";
  const Eigen::VectorXd d = state.P.diagonal();
  if (!(d.minCoeff() > 0.0)) return "non-positive variance";
  const Eigen::VectorXd inv_std = d.cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd correlation = inv_std.asDiagonal() * state.P * inv_std.asDiagonal();
  // Semi-definite is legitimate (a fresh clone duplicates the IMU pose): allow round-off only.
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(correlation);
  if (!(ldlt.vectorD().minCoeff() > -1e-8)) return "covariance not positive semi-definite";
  if (maxStd(state.P, I::kPosition) > limits.max_position_std_m) return "position covariance exploded";
  if (maxStd(state.P, I::kVelocity) > limits.max_velocity_std_mps) return "velocity covariance exploded";
  if (maxStd(state.P, I::kTheta) > limits.max_attitude_std_rad) return "attitude covariance exploded";
  if (state.imu.v_W.norm() > limits.max_speed_mps) return "implausible speed";
  if (state.imu.accel_bias.norm() > limits.max_accel_bias_mps2) return "implausible accelerometer bias";
  if (state.imu.gyro_bias.norm() > limits.max_gyro_bias_radps) return "implausible gyroscope bias";
  return std::nullopt;
}

}  // namespace ssf
