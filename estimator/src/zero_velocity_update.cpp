#include "ssf/estimator/zero_velocity_update.h"

#include <algorithm>
#include <cmath>

#include "ssf/estimator/msckf_update.h"

namespace ssf {

bool zeroVelocityUpdate(MsckfState& state, const std::vector<ImuSample>& samples, double interval_s,
                        const ImuNoise& noise, const ZeroVelocityOptions& options) {
  using I = ImuErrorIndex;
  const bool gyro = options.update_gyro_bias && !samples.empty();
  const int rows = gyro ? 6 : 3;
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(rows, state.dim());
  Eigen::VectorXd r(rows);
  Eigen::VectorXd R_diag(rows);
  const double v_std = zeroVelocityStdMps(noise, interval_s, options);
  H.block<3, 3>(0, I::kVelocity).setIdentity();
  r.head<3>() = -state.imu.v_W;  // z - h(x) with z = 0
  R_diag.head<3>().setConstant(v_std * v_std);
  if (gyro) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const ImuSample& s : samples) mean += s.gyro;
    mean /= static_cast<double>(samples.size());
    const double g_std = zeroVelocityGyroStdRadps(noise, samples.size(), options);
    H.block<3, 3>(3, I::kGyroBias).setIdentity();
    r.tail<3>() = mean - state.imu.gyro_bias;
    R_diag.tail<3>().setConstant(g_std * g_std);
  }
  return ekfUpdate(state, H, r, Eigen::MatrixXd(R_diag.asDiagonal()));
}

}  // namespace ssf
