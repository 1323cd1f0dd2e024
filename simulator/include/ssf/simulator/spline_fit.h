#pragma once
// Least-squares fit of a SplineTrajectory (quintic position, cubic cumulative SO(3)) to
// discrete, noisy pose samples (e.g. KITTI's 10 Hz ground truth), with smoothing priors
// so the fitted motion has plausible derivatives for IMU synthesis:
//   min  sum_i |p(t_i) - p_i|^2 / sigma_p^2 + sum_i |Log(R(t_i)^T R_i)|^2 / sigma_r^2
//      + sum_j |Delta^3 c_j / dt^3|^2 / sigma_jerk^2                 (position control points)
//      + sum_j |(d_j - 2 d_{j-1} + d_{j-2}) / dt^3|^2 / sigma_angular_jerk^2,  d_j = Log(R_{j-1}^T R_j)
// Position and rotation are solved as two Ceres problems (position is linear, one step;
// rotation Gauss-Newton/Levenberg-Marquardt from a SLERP initialization).
#include <vector>

#include "ssf/core/se3.h"
#include "ssf/simulator/spline_trajectory.h"

namespace ssf::simulator {

struct SplineFitOptions {
  double knot_spacing_s = 0.1;          ///< spline knot spacing [s]
  double position_sigma_m = 0.01;       ///< weight of a position sample (its expected noise) [m]
  double rotation_sigma_rad = 2e-4;     ///< weight of a rotation sample [rad]
  double jerk_sigma_mps3 = 3.0;         ///< smoothing: prior std of the jerk per knot [m/s^3]
  double angular_jerk_sigma_radps3 = 2.0;   ///< smoothing: prior std of the angular jerk per knot [rad/s^3]
  int max_iterations = 30;              ///< rotation solver iterations
};

/// Residuals of the fitted spline at the samples.
struct SplineFitResiduals {
  double position_rms_m = 0.0;
  double position_max_m = 0.0;
  double rotation_rms_rad = 0.0;
  double rotation_max_rad = 0.0;
};

/// Fits a spline over [t_s.front(), t_s.back()] to poses T_W_B[i] at times t_s[i] [s]
/// (strictly increasing, at least 2). Throws std::invalid_argument on bad input.
SplineTrajectory fitSplineToPoses(const std::vector<double>& t_s, const std::vector<SE3>& T_W_B,
                                  const SplineFitOptions& options);

/// Residuals of `spline * T_B_X` against `T_W_X[i]` at t_s[i] (T_B_X = identity compares
/// body poses; pass T_B_C to compare camera poses).
SplineFitResiduals splineResiduals(const SplineTrajectory& spline, const std::vector<double>& t_s,
                                   const std::vector<SE3>& T_W_X, const SE3& T_B_X = SE3());

}  // namespace ssf::simulator
