#include "sliding_window_state.h"

namespace ssf::optimizer {

ImuState frameState(const WindowFrame& frame) {
  ImuState state;
  state.t_ns = frame.t_imu_ns;
  const SE3 T = frame.T_W_B();
  state.q_W_B = T.rotation();
  state.p_W_B = T.translation();
  state.v_W = frame.v();
  state.gyro_bias = frame.bg();
  state.accel_bias = frame.ba();
  return state;
}

bool finiteState(const WindowFrame& frame) {
  return Eigen::Map<const Eigen::VectorXd>(frame.pose.data(), kPoseSize).allFinite() &&
         Eigen::Map<const Eigen::VectorXd>(frame.speed_bias.data(), kSpeedBiasSize).allFinite();
}

std::unique_ptr<MarginalizationPrior> makeGaugePrior(WindowFrame& frame, const InitialStdOptions& initial_std,
                                                     double std_inflation, bool static_start) {
  const InitialStdOptions& s = initial_std;
  Eigen::Matrix<double, 15, 1> std_dev;
  std_dev << Eigen::Vector3d::Constant(s.position_m), Eigen::Vector3d::Constant(s.attitude_rad),
      Eigen::Vector3d::Constant(static_start ? s.static_velocity_mps : s.velocity_mps),
      Eigen::Vector3d::Constant(s.gyro_bias_radps), Eigen::Vector3d::Constant(s.accel_bias_mps2);
  LinearPrior prior;
  prior.blocks = {frame.pose.data(), frame.speed_bias.data()};
  prior.ambient_sizes = {kPoseSize, kSpeedBiasSize};
  prior.tangent_sizes = {kPoseTangentSize, kSpeedBiasSize};
  prior.is_pose = {true, false};
  prior.x0 = {Eigen::Map<const Eigen::VectorXd>(frame.pose.data(), kPoseSize),
              Eigen::Map<const Eigen::VectorXd>(frame.speed_bias.data(), kSpeedBiasSize)};
  prior.J = (std_inflation * std_dev).cwiseInverse().asDiagonal();
  prior.r0 = Eigen::VectorXd::Zero(15);
  return std::make_unique<MarginalizationPrior>(std::move(prior));
}

}  // namespace ssf::optimizer
