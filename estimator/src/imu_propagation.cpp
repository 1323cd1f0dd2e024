#include "ssf/estimator/imu_propagation.h"

#include <stdexcept>
#include <string>

#include "ssf/core/so3.h"

namespace ssf {
namespace {

using Quaternion4 = Eigen::Vector4d;  // (w, x, y, z) for RK4 arithmetic

Quaternion4 toVector(const Eigen::Quaterniond& q) { return {q.w(), q.x(), q.y(), q.z()}; }
Eigen::Quaterniond toQuaternion(const Quaternion4& v) { return Eigen::Quaterniond(v[0], v[1], v[2], v[3]).normalized(); }

// q' = 1/2 q (x) (0, w)
Quaternion4 quaternionRate(const Quaternion4& q, const Eigen::Vector3d& w) {
  const Eigen::Quaterniond dq = Eigen::Quaterniond(q[0], q[1], q[2], q[3]) * Eigen::Quaterniond(0.0, w.x(), w.y(), w.z());
  return 0.5 * toVector(dq);
}

struct Derivative {
  Quaternion4 q;
  Eigen::Vector3d p;
  Eigen::Vector3d v;
};

}  // namespace

ImuSample interpolateImu(const ImuSample& a, const ImuSample& b, TimestampNs t_ns) {
  if (b.t_ns == a.t_ns) return a;
  const double alpha = static_cast<double>(t_ns - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  ImuSample out;
  out.t_ns = t_ns;
  out.gyro = (1.0 - alpha) * a.gyro + alpha * b.gyro;
  out.accel = (1.0 - alpha) * a.accel + alpha * b.accel;
  return out;
}

ImuState propagateStep(const ImuState& state, const ImuSample& a, const ImuSample& b, const ImuNoise& noise,
                       ImuStepJacobians* jacobians) {
  const double dt = nsToSeconds(b.t_ns - a.t_ns);
  ImuState out = state;
  out.t_ns = b.t_ns;
  if (dt <= 0.0) {
    if (jacobians) {
      jacobians->Phi.setIdentity();
      jacobians->Qd.setZero();
    }
    return out;
  }

  // Bias-corrected readings, linear in tau in [0, dt].
  const Eigen::Vector3d w0 = a.gyro - state.gyro_bias, w1 = b.gyro - state.gyro_bias;
  const Eigen::Vector3d a0 = a.accel - state.accel_bias, a1 = b.accel - state.accel_bias;
  auto gyroAt = [&](double s) { return (1.0 - s) * w0 + s * w1; };  // s = tau / dt
  auto accelAt = [&](double s) { return (1.0 - s) * a0 + s * a1; };
  auto f = [&](const Quaternion4& q, const Eigen::Vector3d& v, double s) {
    const Eigen::Quaterniond qn = toQuaternion(q);
    return Derivative{quaternionRate(q, gyroAt(s)), v, qn * accelAt(s) + kGravityW};
  };

  const Quaternion4 q0 = toVector(state.q_W_B);
  const Eigen::Vector3d& p0 = state.p_W_B;
  const Eigen::Vector3d& v0 = state.v_W;
  const Derivative k1 = f(q0, v0, 0.0);
  const Derivative k2 = f(q0 + 0.5 * dt * k1.q, v0 + 0.5 * dt * k1.v, 0.5);
  const Derivative k3 = f(q0 + 0.5 * dt * k2.q, v0 + 0.5 * dt * k2.v, 0.5);
  const Derivative k4 = f(q0 + dt * k3.q, v0 + dt * k3.v, 1.0);
  out.q_W_B = toQuaternion(q0 + dt / 6.0 * (k1.q + 2.0 * k2.q + 2.0 * k3.q + k4.q));
  out.p_W_B = p0 + dt / 6.0 * (k1.p + 2.0 * k2.p + 2.0 * k3.p + k4.p);
  out.v_W = v0 + dt / 6.0 * (k1.v + 2.0 * k2.v + 2.0 * k3.v + k4.v);

  if (jacobians) {
    // Phi solves the variational equation Phi' = F(t) Phi, integrated with the
    // same RK4 stages as the mean so that it is accurate to O(dt^5).
    using I = ImuErrorIndex;
    auto errorDynamics = [&](const Quaternion4& q, double s) {
      const Eigen::Matrix3d R = toQuaternion(q).toRotationMatrix();
      ImuTransition F = ImuTransition::Zero();
      F.block<3, 3>(I::kTheta, I::kTheta) = -so3::hat(gyroAt(s));
      F.block<3, 3>(I::kTheta, I::kGyroBias) = -Eigen::Matrix3d::Identity();
      F.block<3, 3>(I::kPosition, I::kVelocity) = Eigen::Matrix3d::Identity();
      F.block<3, 3>(I::kVelocity, I::kTheta) = -R * so3::hat(accelAt(s));
      F.block<3, 3>(I::kVelocity, I::kAccelBias) = -R;
      return F;
    };
    const ImuTransition Id = ImuTransition::Identity();
    const ImuTransition K1 = errorDynamics(q0, 0.0);
    const ImuTransition K2 = errorDynamics(q0 + 0.5 * dt * k1.q, 0.5) * (Id + 0.5 * dt * K1);
    const ImuTransition K3 = errorDynamics(q0 + 0.5 * dt * k2.q, 0.5) * (Id + 0.5 * dt * K2);
    const ImuTransition K4 = errorDynamics(q0 + dt * k3.q, 1.0) * (Id + dt * K3);
    jacobians->Phi = Id + dt / 6.0 * (K1 + 2.0 * K2 + 2.0 * K3 + K4);

    // G Qc G^T is diagonal: isotropic accelerometer noise is unchanged by R.
    ImuCovariance GQGt = ImuCovariance::Zero();
    GQGt.block<3, 3>(I::kTheta, I::kTheta).diagonal().setConstant(noise.gyro_noise_density * noise.gyro_noise_density);
    GQGt.block<3, 3>(I::kVelocity, I::kVelocity).diagonal().setConstant(noise.accel_noise_density * noise.accel_noise_density);
    GQGt.block<3, 3>(I::kGyroBias, I::kGyroBias).diagonal().setConstant(noise.gyro_random_walk * noise.gyro_random_walk);
    GQGt.block<3, 3>(I::kAccelBias, I::kAccelBias).diagonal().setConstant(noise.accel_random_walk * noise.accel_random_walk);
    jacobians->Qd = 0.5 * dt * (jacobians->Phi * GQGt * jacobians->Phi.transpose() + GQGt);
  }
  return out;
}

ImuState propagate(const ImuState& state, const std::vector<ImuSample>& samples, TimestampNs t_end_ns,
                   const ImuNoise& noise, ImuCovariance* covariance) {
  if (t_end_ns < state.t_ns) {
    throw std::invalid_argument("propagate: end time " + std::to_string(t_end_ns) + " before state time " +
                                std::to_string(state.t_ns));
  }
  if (samples.empty() || samples.front().t_ns > state.t_ns || samples.back().t_ns < t_end_ns) {
    throw std::invalid_argument("propagate: IMU samples do not cover [" + std::to_string(state.t_ns) + ", " +
                                std::to_string(t_end_ns) + "] ns");
  }
  ImuState current = state;
  ImuStepJacobians step;
  // First sample after the state's time.
  std::size_t i = 0;
  while (i + 1 < samples.size() && samples[i + 1].t_ns <= state.t_ns) ++i;
  ImuSample previous = interpolateImu(samples[i], samples[std::min(i + 1, samples.size() - 1)], state.t_ns);
  for (std::size_t j = i + 1; j < samples.size() && current.t_ns < t_end_ns; ++j) {
    const ImuSample next = samples[j].t_ns <= t_end_ns ? samples[j] : interpolateImu(samples[j - 1], samples[j], t_end_ns);
    current = propagateStep(current, previous, next, noise, covariance ? &step : nullptr);
    if (covariance) *covariance = step.Phi * *covariance * step.Phi.transpose() + step.Qd;
    previous = next;
  }
  return current;
}

}  // namespace ssf
