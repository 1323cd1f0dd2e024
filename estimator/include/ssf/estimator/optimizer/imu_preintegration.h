#pragma once
// On-manifold IMU preintegration (Forster et al., "On-Manifold Preintegration for
// Real-Time Visual-Inertial Odometry", T-RO 2017) between two keyframes i and j.
//
// Preintegrated deltas at the bias linearization point (b̄g, b̄a), body frame of i:
//   ΔR_ij = Π_k Exp((ω_k - b̄g) dt_k)
//   Δv_ij = Σ_k ΔR_ik^mid (a_k - b̄a) dt_k
//   Δp_ij = Σ_k [Δv_ik dt_k + ½ ΔR_ik^mid (a_k - b̄a) dt_k²]
// Integration scheme (one step of `integrate(dt, gyro, accel)`, the reading held
// constant over dt): rotation exactly, R_{k+1} = R_k Exp(ω dt); velocity and position
// with the rotation at the middle of the step, ΔR^mid = R_k Exp(ω dt / 2) — the
// midpoint rule, second order in ω dt where Forster's Euler step (ΔR_k) is first
// order (at 1 rad/s and 200 Hz Euler's velocity bias is ~1e-4 m/s per step, far above
// the accelerometer's white noise; the midpoint's is ~1e-6). `integrateRange` feeds
// each sample interval the mean of its two end readings, so the readings are
// trapezoidal too.
//
// Error state (15), in this order everywhere (covariance, Jacobians, ImuFactor residual):
//   [δθ (3), δv (3), δp (3), δbg (3), δba (3)]
// with ΔR_true = ΔR Exp(δθ), Δv_true = Δv + δv, Δp_true = Δp + δp, and δbg, δba the
// random-walk departure of the bias at the current time from its value at i.
// Covariance: Σ_{k+1} = A Σ_k Aᵀ + B Q Bᵀ with the discrete noise of ImuNoise
// (white noise σ/√dt, bias step σ_b √dt), starting from 0 at i. The bias-walk rows make
// it the 15x15 covariance of the ImuFactor residual (deltas correlated with the walk).
//
// Bias Jacobians (w.r.t. the bias at i, at the linearization point) and the first-order
// correction for a bias b = b̄ + δb:
//   ΔR(b) ≈ ΔR Exp(∂R/∂bg δbg),  Δv(b) ≈ Δv + ∂v/∂bg δbg + ∂v/∂ba δba,  Δp likewise.
// When the estimate moves far from b̄ (`biasChangeExceeds`), `repropagate` re-integrates
// the stored readings at the new linearization point.
//
// Bridged holes (ImuHoleModel): readings interpolated across a hole say nothing about the
// motion inside it, so a step that bridges one adds the covariance of the unknown motion
// (holeMotionCovariance) to the delta rows; the bias random walk keeps its normal noise
// (biases do not jump in a hole).
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ssf/estimator/imu.h"
#include "ssf/core/time.h"

namespace ssf::optimizer {

inline constexpr int kPreintegrationDim = 15;
using PreintegrationCovariance = Eigen::Matrix<double, kPreintegrationDim, kPreintegrationDim>;

/// Offsets of each block in the 15-dim preintegration error state / ImuFactor residual.
struct PreintegrationIndex {
  static constexpr int kRotation = 0;
  static constexpr int kVelocity = 3;
  static constexpr int kPosition = 6;
  static constexpr int kGyroBias = 9;
  static constexpr int kAccelBias = 12;
};

/// When the bias estimate has moved this far from the linearization point, the
/// first-order correction is no longer trusted and the window should `repropagate`.
struct RepropagationThresholds {
  double gyro_bias_change = 0.01;   ///< [rad/s] |bg - b̄g|; ~0.6°/s
  double accel_bias_change = 0.1;   ///< [m/s^2] |ba - b̄a|
};

/// The unknown motion inside an IMU hole: the true angular rate and specific force depart
/// from the interpolated readings as random walks (Brownian motion from the hole's start,
/// an upper bound on the bridge pinned at both ends) with these densities. Integrated
/// once and twice over a hole of length τ (k-fold integrated Brownian motion, variance
/// q² τ^(2k+1) / ((k!)² (2k+1))), per axis:
///   var δθ = q_ω² τ³/3
///   var δv = q_a² τ³/3 + |a|² q_ω² τ⁵/20        (|a| the specific force: tilt error)
///   var δp = q_a² τ⁵/20 + |a|² q_ω² τ⁷/252
///   cov(δv, δp) = q_a² τ⁴/8 + |a|² q_ω² τ⁶/72
/// (the δθ–δv cross terms are left out: the rest stays positive semi-definite).
/// The information of a bridged window thus falls with the hole's length (as τ⁻³ and
/// faster), where one global scale on all 15 dims treated a 10 ms and a 100 ms hole alike
/// and let the biases jump.
/// Defaults measured on the real EuRoC flights V1_03_difficult / V2_02_medium (../shared/data,
/// the most agile here): RMS change of a reading over a 50-100 ms lag / √lag, per axis, is
/// 0.58-0.69 rad/s per √s (gyro) and 4.1-7.8 m/s² per √s (accelerometer, vibration included);
/// the simulated profiles stay below (hand-held 0.3 / 3.8, car 0.06 / 0.6, MAV 0.03 / 0.2).
struct ImuHoleModel {
  double angular_acceleration_density = 0.7;  ///< q_ω [rad/s² /√Hz] (rad/s per √s)
  double jerk_density = 6.0;                  ///< q_a [m/s³ /√Hz] (m/s² per √s)
};

/// Covariance (15x15, PreintegrationIndex order, zero bias rows) the unknown motion of a
/// hole of length hole_s [s] adds, for a specific force of norm accel_norm [m/s²].
PreintegrationCovariance holeMotionCovariance(double hole_s, double accel_norm, const ImuHoleModel& model);

class ImuPreintegration {
 public:
  /// Starts an empty preintegration (Δt = 0, ΔR = I, zero covariance) at the bias
  /// linearization point (gyro_bias, accel_bias).
  ImuPreintegration(const Eigen::Vector3d& gyro_bias, const Eigen::Vector3d& accel_bias, const ImuNoise& noise);

  /// One step of length dt [s] > 0 with readings gyro [rad/s], accel [m/s^2] held
  /// constant over it. Updates deltas, bias Jacobians and covariance; keeps the reading
  /// for `repropagate`. Throws std::invalid_argument when dt <= 0 or not finite.
  void integrate(double dt, const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel);

  /// Like `integrate` for a step that bridges an IMU hole: after the step the covariance
  /// gains holeMotionCovariance(dt, |accel − b̄a|, model) (kept for `repropagate`).
  void integrateHole(double dt, const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel, const ImuHoleModel& model);

  /// Total bridged-hole time integrated so far [s].
  double holeTime() const { return hole_time_; }

  /// Re-integrates every stored step at the new bias linearization point.
  void repropagate(const Eigen::Vector3d& gyro_bias, const Eigen::Vector3d& accel_bias);

  /// True when (bg, ba) is farther from the linearization point than `thresholds`.
  bool biasChangeExceeds(const Eigen::Vector3d& gyro_bias, const Eigen::Vector3d& accel_bias,
                         const RepropagationThresholds& thresholds = {}) const;

  double deltaTime() const { return delta_t_; }  ///< [s] Σ dt
  std::size_t stepCount() const { return steps_.size(); }

  // Deltas at the linearization point.
  const Eigen::Quaterniond& deltaRotation() const { return delta_q_; }  ///< ΔR_ij (body i <- body j)
  const Eigen::Vector3d& deltaVelocity() const { return delta_v_; }     ///< [m/s] in body i
  const Eigen::Vector3d& deltaPosition() const { return delta_p_; }     ///< [m] in body i

  // First-order bias-corrected deltas (the formulas in the header comment).
  Eigen::Quaterniond correctedDeltaRotation(const Eigen::Vector3d& gyro_bias) const;
  Eigen::Vector3d correctedDeltaVelocity(const Eigen::Vector3d& gyro_bias, const Eigen::Vector3d& accel_bias) const;
  Eigen::Vector3d correctedDeltaPosition(const Eigen::Vector3d& gyro_bias, const Eigen::Vector3d& accel_bias) const;

  // Bias Jacobians at the linearization point (∂ΔR/∂bg is the right-perturbation one).
  const Eigen::Matrix3d& dRotation_dGyroBias() const { return dR_dbg_; }
  const Eigen::Matrix3d& dVelocity_dGyroBias() const { return dv_dbg_; }
  const Eigen::Matrix3d& dVelocity_dAccelBias() const { return dv_dba_; }
  const Eigen::Matrix3d& dPosition_dGyroBias() const { return dp_dbg_; }
  const Eigen::Matrix3d& dPosition_dAccelBias() const { return dp_dba_; }

  const Eigen::Vector3d& linearizationGyroBias() const { return bg_lin_; }   ///< b̄g [rad/s]
  const Eigen::Vector3d& linearizationAccelBias() const { return ba_lin_; }  ///< b̄a [m/s^2]

  /// 15x15 covariance of [δθ, δv, δp, δbg, δba] (PreintegrationIndex order).
  const PreintegrationCovariance& covariance() const { return covariance_; }
  /// S with Sᵀ S = covariance⁻¹, so that S r is a whitened residual: S = L⁻¹ (lower
  /// triangular) from the LLT L Lᵀ of the covariance — the same cost as the LLT of the
  /// information, without inverting the badly scaled covariance first. A relative
  /// jitter of 1e-9 on the diagonal keeps a one-step covariance (exactly singular:
  /// δp = δv dt/2) factorable. Throws std::logic_error before the first step.
  PreintegrationCovariance sqrtInformation() const;

  const ImuNoise& noise() const { return noise_; }

 private:
  struct Step {
    double dt;
    Eigen::Vector3d gyro;
    Eigen::Vector3d accel;
    bool hole = false;
    ImuHoleModel hole_model{};
  };
  void reset();
  void propagate(const Step& step);

  ImuNoise noise_;
  Eigen::Vector3d bg_lin_, ba_lin_;
  std::vector<Step> steps_;

  double delta_t_ = 0.0;
  double hole_time_ = 0.0;
  Eigen::Quaterniond delta_q_;
  Eigen::Vector3d delta_v_, delta_p_;
  Eigen::Matrix3d dR_dbg_, dv_dbg_, dv_dba_, dp_dbg_, dp_dba_;
  PreintegrationCovariance covariance_;
};

/// Integrates `samples` over [t0_ns, t1_ns] into `preintegration` (usually a fresh one):
/// readings are interpolated linearly at t0 and t1, and each interval between
/// consecutive readings is one `integrate` step with the mean of its end readings.
/// Samples must be sorted and bracket [t0, t1] (t0 < t1); throws std::invalid_argument otherwise.
/// With `hole`, a step whose two bracketing samples are more than max_gap_s apart is
/// integrated with `integrateHole` (the part of the hole inside [t0, t1]).
struct BridgedHoles {
  double max_gap_s = 0.03;   ///< larger sample spacing is a hole [s]
  ImuHoleModel model;
};
void integrateRange(ImuPreintegration& preintegration, const std::vector<ImuSample>& samples, TimestampNs t0_ns,
                    TimestampNs t1_ns, const BridgedHoles* holes = nullptr);

}  // namespace ssf::optimizer
