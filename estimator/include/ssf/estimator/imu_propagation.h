#pragma once
// IMU mean and covariance propagation between two IMU samples.
//
// Mean: RK4 on (q, p, v) with bias-corrected gyro and accelerometer readings
// interpolated linearly between the two samples; biases are constant over a step.
// Covariance: P' = Phi P Phi^T + Qd, with Phi from RK4 on Phi' = F(t) Phi and Qd from the continuous densities of
// ImuNoise by trapezoidal integration. Continuous error dynamics (right error):
//   dtheta' = -[w]x dtheta - dbg - n_g
//   dp'     = dv
//   dv'     = -R [a]x dtheta - R dba - R n_a
//   dbg'    = n_bg,   dba' = n_ba          (w = w_m - bg, a = a_m - ba)
#include <vector>

#include "ssf/estimator/imu.h"
#include "ssf/estimator/imu_state.h"

namespace ssf {

using ImuTransition = Eigen::Matrix<double, kImuErrorDim, kImuErrorDim>;

struct ImuStepJacobians {
  ImuTransition Phi;   ///< d(error at t1) / d(error at t0)
  ImuCovariance Qd;    ///< discrete process noise added over the step
};

/// Propagates `state`, taken to be at a.t_ns, to b.t_ns. Returns the new state; fills `jacobians` when given.
ImuState propagateStep(const ImuState& state, const ImuSample& a, const ImuSample& b, const ImuNoise& noise,
                       ImuStepJacobians* jacobians = nullptr);

/// Reading at time t by linear interpolation between a and b (a.t_ns <= t <= b.t_ns).
ImuSample interpolateImu(const ImuSample& a, const ImuSample& b, TimestampNs t_ns);

/// Propagates state and covariance through every sample in `samples` up to t_end_ns
/// (interpolating the last reading). Samples must bracket [state.t_ns, t_end_ns];
/// throws std::invalid_argument otherwise. `covariance` may be null (mean only).
ImuState propagate(const ImuState& state, const std::vector<ImuSample>& samples, TimestampNs t_end_ns,
                   const ImuNoise& noise, ImuCovariance* covariance = nullptr);

}  // namespace ssf
