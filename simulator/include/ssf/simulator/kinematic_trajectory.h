#pragma once
// A continuous-time body trajectory with analytic derivatives: what the renderer and
// the IMU synthesizer need, whoever made it (the profile generators here, or a spline
// fitted to real EuRoC/KITTI poses later).
//
// Frames: W world (z up, gravity (0, 0, -9.81)), B body = IMU. T_W_B maps body points to
// the world. Time is in seconds on the trajectory's own clock (the IMU clock), starting
// at startTime(); callers convert to int64 nanoseconds at the API edge.
#include <Eigen/Core>

#include "ssf/core/se3.h"

namespace ssf::simulator {

/// Pose and derivatives at one instant.
struct KinematicState {
  SE3 T_W_B;                                          ///< body -> world
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();      ///< velocity of B in W [m/s]
  Eigen::Vector3d a_W = Eigen::Vector3d::Zero();      ///< acceleration of B in W (no gravity) [m/s^2]
  Eigen::Vector3d omega_B = Eigen::Vector3d::Zero();  ///< angular velocity (R_W_B^T dR_W_B/dt)^vee [rad/s]
};

class KinematicTrajectory {
 public:
  virtual ~KinematicTrajectory() = default;
  /// First and last time that evaluate() accepts [s].
  virtual double startTime() const = 0;
  virtual double endTime() const = 0;
  /// State at t in [startTime(), endTime()] [s]; throws std::out_of_range outside.
  virtual KinematicState evaluate(double t_s) const = 0;
};

}  // namespace ssf::simulator
