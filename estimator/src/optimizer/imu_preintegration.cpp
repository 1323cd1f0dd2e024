#include "ssf/estimator/optimizer/imu_preintegration.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "ssf/estimator/imu_propagation.h"
#include "ssf/core/so3.h"

namespace ssf::optimizer {

namespace {
using Index = PreintegrationIndex;
}  // namespace

ImuPreintegration::ImuPreintegration(const Eigen::Vector3d& gyro_bias, const Eigen::Vector3d& accel_bias,
                                     const ImuNoise& noise)
    : noise_(noise), bg_lin_(gyro_bias), ba_lin_(accel_bias) {
  reset();
}

PreintegrationCovariance holeMotionCovariance(double hole_s, double accel_norm, const ImuHoleModel& model) {
  const double t = hole_s;
  const double qw2 = model.angular_acceleration_density * model.angular_acceleration_density;
  const double qa2 = model.jerk_density * model.jerk_density;
  const double tilt2 = accel_norm * accel_norm * qw2;   // the attitude error rotates |a| into δv
  const double t3 = t * t * t, t4 = t3 * t, t5 = t4 * t, t6 = t5 * t, t7 = t6 * t;
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  PreintegrationCovariance c = PreintegrationCovariance::Zero();
  c.block<3, 3>(Index::kRotation, Index::kRotation) = qw2 * t3 / 3.0 * I;
  c.block<3, 3>(Index::kVelocity, Index::kVelocity) = (qa2 * t3 / 3.0 + tilt2 * t5 / 20.0) * I;
  c.block<3, 3>(Index::kPosition, Index::kPosition) = (qa2 * t5 / 20.0 + tilt2 * t7 / 252.0) * I;
  const Eigen::Matrix3d vp = (qa2 * t4 / 8.0 + tilt2 * t6 / 72.0) * I;
  c.block<3, 3>(Index::kVelocity, Index::kPosition) = vp;
  c.block<3, 3>(Index::kPosition, Index::kVelocity) = vp;
  return c;
}

void ImuPreintegration::reset() {
  delta_t_ = 0.0;
  hole_time_ = 0.0;
  delta_q_.setIdentity();
  delta_v_.setZero();
  delta_p_.setZero();
  dR_dbg_.setZero();
  dv_dbg_.setZero();
  dv_dba_.setZero();
  dp_dbg_.setZero();
  dp_dba_.setZero();
  covariance_.setZero();
}

void ImuPreintegration::integrate(double dt, const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel) {
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw std::invalid_argument("ImuPreintegration::integrate: dt must be finite and > 0, got " + std::to_string(dt));
  steps_.push_back(Step{dt, gyro, accel});
  propagate(steps_.back());
}

void ImuPreintegration::integrateHole(double dt, const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel,
                                      const ImuHoleModel& model) {
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw std::invalid_argument("ImuPreintegration::integrateHole: dt must be finite and > 0, got " + std::to_string(dt));
  steps_.push_back(Step{dt, gyro, accel, true, model});
  propagate(steps_.back());
}

void ImuPreintegration::repropagate(const Eigen::Vector3d& gyro_bias, const Eigen::Vector3d& accel_bias) {
  bg_lin_ = gyro_bias;
  ba_lin_ = accel_bias;
  reset();
  for (const Step& step : steps_) propagate(step);
}

bool ImuPreintegration::biasChangeExceeds(const Eigen::Vector3d& gyro_bias, const Eigen::Vector3d& accel_bias,
                                          const RepropagationThresholds& thresholds) const {
  return (gyro_bias - bg_lin_).norm() > thresholds.gyro_bias_change ||
         (accel_bias - ba_lin_).norm() > thresholds.accel_bias_change;
}

// One midpoint step; the error-state recursion is derived in the header's notation:
//   δθ'   = dRᵀ δθ - Jr(ω dt) dt (δbg + n_g)
//   δθmid = Rhᵀ δθ - Jr(ω dt/2) dt/2 (δbg + n_g)          (Rh = Exp(ω dt/2))
//   δv'   = δv + dt (M δθmid - Rmid (δba + n_a))            (M = -Rmid [a]x)
//   δp'   = δp + dt δv + dt²/2 (M δθmid - Rmid (δba + n_a))
void ImuPreintegration::propagate(const Step& step) {
  const double dt = step.dt;
  const double dt2 = dt * dt;
  const Eigen::Vector3d w = step.gyro - bg_lin_;
  const Eigen::Vector3d a = step.accel - ba_lin_;
  const Eigen::Vector3d theta = w * dt;
  const Eigen::Matrix3d dR = so3::exp(theta);
  const Eigen::Matrix3d Rh = so3::exp(0.5 * theta);
  const Eigen::Matrix3d Jr = so3::rightJacobian(theta);
  const Eigen::Matrix3d Jr_half = so3::rightJacobian(0.5 * theta);
  const Eigen::Matrix3d R = delta_q_.toRotationMatrix();
  const Eigen::Matrix3d R_mid = R * Rh;
  const Eigen::Vector3d a_i = R_mid * a;  // specific force in body i
  const Eigen::Matrix3d M = -R_mid * so3::hat(a);

  // d(δθmid)/d(δθ) and d(δθmid)/d(δbg or n_g).
  const Eigen::Matrix3d mid_theta = Rh.transpose();
  const Eigen::Matrix3d mid_bg = -0.5 * dt * Jr_half;

  // Bias Jacobians (right-hand sides use the values before the step).
  const Eigen::Matrix3d dmid_dbg = mid_theta * dR_dbg_ + mid_bg;
  dp_dbg_ += dt * dv_dbg_ + 0.5 * dt2 * M * dmid_dbg;
  dp_dba_ += dt * dv_dba_ - 0.5 * dt2 * R_mid;
  dv_dbg_ += dt * M * dmid_dbg;
  dv_dba_ += -dt * R_mid;
  dR_dbg_ = dR.transpose() * dR_dbg_ - dt * Jr;

  // Covariance: only the 9 delta rows of the transition differ from the identity, so
  // Σ' = A Σ Aᵀ + B Q Bᵀ is formed block-wise (A9 = those rows).
  Eigen::Matrix<double, 9, kPreintegrationDim> A9 = Eigen::Matrix<double, 9, kPreintegrationDim>::Zero();
  A9.block<3, 3>(Index::kRotation, Index::kRotation) = dR.transpose();
  A9.block<3, 3>(Index::kRotation, Index::kGyroBias) = -dt * Jr;
  A9.block<3, 3>(Index::kVelocity, Index::kRotation) = dt * M * mid_theta;
  A9.block<3, 3>(Index::kVelocity, Index::kVelocity).setIdentity();
  A9.block<3, 3>(Index::kVelocity, Index::kGyroBias) = dt * M * mid_bg;
  A9.block<3, 3>(Index::kVelocity, Index::kAccelBias) = -dt * R_mid;
  A9.block<3, 3>(Index::kPosition, Index::kRotation) = 0.5 * dt2 * M * mid_theta;
  A9.block<3, 3>(Index::kPosition, Index::kVelocity) = dt * Eigen::Matrix3d::Identity();
  A9.block<3, 3>(Index::kPosition, Index::kPosition).setIdentity();
  A9.block<3, 3>(Index::kPosition, Index::kGyroBias) = 0.5 * dt2 * M * mid_bg;
  A9.block<3, 3>(Index::kPosition, Index::kAccelBias) = -0.5 * dt2 * R_mid;

  // The white noises enter the delta rows through the same columns as δbg and δba.
  Eigen::Matrix<double, 9, 6> B9;
  B9.leftCols<3>() = A9.block<9, 3>(0, Index::kGyroBias);
  B9.rightCols<3>() = A9.block<9, 3>(0, Index::kAccelBias);
  const double var_g = std::pow(noise_.gyroNoiseStd(dt), 2);
  const double var_a = std::pow(noise_.accelNoiseStd(dt), 2);
  const double var_bg = std::pow(noise_.gyroBiasStepStd(dt), 2);
  const double var_ba = std::pow(noise_.accelBiasStepStd(dt), 2);

  const Eigen::Matrix<double, 9, kPreintegrationDim> A9P = A9 * covariance_;
  Eigen::Matrix<double, 9, 9> P99 = A9P * A9.transpose();
  P99.noalias() += var_g * B9.leftCols<3>() * B9.leftCols<3>().transpose();
  P99.noalias() += var_a * B9.rightCols<3>() * B9.rightCols<3>().transpose();
  const Eigen::Matrix<double, 9, 6> P9b = A9P.rightCols<6>();
  covariance_.topLeftCorner<9, 9>() = 0.5 * (P99 + P99.transpose());
  covariance_.topRightCorner<9, 6>() = P9b;
  covariance_.bottomLeftCorner<6, 9>() = P9b.transpose();
  covariance_.block<3, 3>(Index::kGyroBias, Index::kGyroBias).diagonal().array() += var_bg;
  covariance_.block<3, 3>(Index::kAccelBias, Index::kAccelBias).diagonal().array() += var_ba;
  if (step.hole) {
    covariance_ += holeMotionCovariance(dt, a.norm(), step.hole_model);
    hole_time_ += dt;
  }

  // Mean (after the Jacobians, which use the rotation before the step).
  delta_p_ += dt * delta_v_ + 0.5 * dt2 * a_i;
  delta_v_ += dt * a_i;
  delta_q_ = (delta_q_ * so3::expQuat(theta)).normalized();
  delta_t_ += dt;
}

Eigen::Quaterniond ImuPreintegration::correctedDeltaRotation(const Eigen::Vector3d& gyro_bias) const {
  return (delta_q_ * so3::expQuat(dR_dbg_ * (gyro_bias - bg_lin_))).normalized();
}

Eigen::Vector3d ImuPreintegration::correctedDeltaVelocity(const Eigen::Vector3d& gyro_bias,
                                                          const Eigen::Vector3d& accel_bias) const {
  return delta_v_ + dv_dbg_ * (gyro_bias - bg_lin_) + dv_dba_ * (accel_bias - ba_lin_);
}

Eigen::Vector3d ImuPreintegration::correctedDeltaPosition(const Eigen::Vector3d& gyro_bias,
                                                          const Eigen::Vector3d& accel_bias) const {
  return delta_p_ + dp_dbg_ * (gyro_bias - bg_lin_) + dp_dba_ * (accel_bias - ba_lin_);
}

PreintegrationCovariance ImuPreintegration::sqrtInformation() const {
  if (steps_.empty()) throw std::logic_error("ImuPreintegration::sqrtInformation: nothing integrated");
  PreintegrationCovariance regularized = covariance_;
  regularized.diagonal() *= 1.0 + 1e-9;
  const Eigen::LLT<PreintegrationCovariance> llt(regularized);
  if (llt.info() != Eigen::Success)
    throw std::runtime_error("ImuPreintegration::sqrtInformation: covariance not positive definite");
  PreintegrationCovariance S = PreintegrationCovariance::Identity();
  llt.matrixL().solveInPlace(S);  // S = L⁻¹
  return S;
}

void integrateRange(ImuPreintegration& preintegration, const std::vector<ImuSample>& samples, TimestampNs t0_ns,
                    TimestampNs t1_ns, const BridgedHoles* holes) {
  if (t0_ns >= t1_ns) throw std::invalid_argument("integrateRange: t0 must be before t1");
  if (samples.size() < 2 || samples.front().t_ns > t0_ns || samples.back().t_ns < t1_ns)
    throw std::invalid_argument("integrateRange: samples do not bracket [" + std::to_string(t0_ns) + ", " +
                                std::to_string(t1_ns) + "]");
  // First sample strictly after t0; the one before it is at or before t0.
  auto next = std::upper_bound(samples.begin(), samples.end(), t0_ns,
                               [](TimestampNs t, const ImuSample& s) { return t < s.t_ns; });
  ImuSample previous = interpolateImu(*(next - 1), *next, t0_ns);
  for (; previous.t_ns < t1_ns; ++next) {
    const ImuSample current = next->t_ns <= t1_ns ? *next : interpolateImu(*(next - 1), *next, t1_ns);
    if (current.t_ns <= previous.t_ns)
      throw std::invalid_argument("integrateRange: samples are not strictly increasing in time");
    const double dt = nsToSeconds(current.t_ns - previous.t_ns);
    const Eigen::Vector3d gyro = 0.5 * (previous.gyro + current.gyro);
    const Eigen::Vector3d accel = 0.5 * (previous.accel + current.accel);
    // The real samples around this step (t0 / t1 may be interpolated inside a hole).
    const bool in_hole = holes && nsToSeconds(next->t_ns - (next - 1)->t_ns) > holes->max_gap_s;
    if (in_hole) {
      preintegration.integrateHole(dt, gyro, accel, holes->model);
    } else {
      preintegration.integrate(dt, gyro, accel);
    }
    previous = current;
  }
}

}  // namespace ssf::optimizer
