#pragma once
// The inertial navigation state shared by every estimator.
//
// Error state (15): [dtheta, dp, dv, dbg, dba] with
//   R_W_B = R̂_W_B Exp(dtheta)   (rotation error on the right, in the body frame)
//   p = p̂ + dp, v = v̂ + dv, bg = b̂g + dbg, ba = b̂a + dba.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ssf/core/se3.h"
#include "ssf/core/time.h"

namespace ssf {

struct ImuState {
  TimestampNs t_ns = 0;                                          ///< [ns] IMU clock
  Eigen::Quaterniond q_W_B = Eigen::Quaterniond::Identity();     ///< body -> world
  Eigen::Vector3d p_W_B = Eigen::Vector3d::Zero();               ///< [m]
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();                 ///< [m/s]
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();           ///< [rad/s]
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();          ///< [m/s^2]

  SE3 pose() const { return SE3(q_W_B, p_W_B); }
};

inline constexpr int kImuErrorDim = 15;
using ImuCovariance = Eigen::Matrix<double, kImuErrorDim, kImuErrorDim>;
using ImuErrorVector = Eigen::Matrix<double, kImuErrorDim, 1>;

/// Offsets of each block inside the 15-dim error state.
struct ImuErrorIndex {
  static constexpr int kTheta = 0;
  static constexpr int kPosition = 3;
  static constexpr int kVelocity = 6;
  static constexpr int kGyroBias = 9;
  static constexpr int kAccelBias = 12;
};

/// state (+) dx, the retraction matching the error-state definition above.
ImuState boxPlus(const ImuState& state, const ImuErrorVector& dx);
/// a (-) b such that boxPlus(b, a (-) b) == a.
ImuErrorVector boxMinus(const ImuState& a, const ImuState& b);

}  // namespace ssf
