#pragma once
// Smooth trajectory from uniform B-splines with analytic derivatives:
//  - position: a uniform B-spline of order 6 (quintic, C^4), so acceleration is smooth;
//  - attitude: a cumulative uniform B-spline of order 4 on SO(3) (cubic, C^2),
//      R(t) = R_i * prod_{j=1..3} Exp(B~_j(u) * Log(R_{i+j-1}^T R_{i+j})),
//    whose body angular velocity follows the recursion
//      w_j = A_j^T w_{j-1} + dB~_j/dt * d_j,  A_j = Exp(B~_j d_j)
//    (Sommer et al., "Efficient Derivative Computation for Cumulative B-Splines on Lie
//    Groups", CVPR 2020).
// Control points are placed at uniform knot times; fitFromSamples() centres control point
// j on time t0 + (j - (k - 2) / 2) dt, so the curve follows a densely sampled reference
// motion with an error of order dt^2 times its second derivative.
#include <functional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ssf/simulator/kinematic_trajectory.h"

namespace ssf::simulator {

/// Reference pose sampled by fitFromSamples (body -> world at time t [s]).
using PoseFunction = std::function<SE3(double t_s)>;

class SplineTrajectory final : public KinematicTrajectory {
 public:
  static constexpr int kPositionOrder = 6;  ///< quintic
  static constexpr int kRotationOrder = 4;  ///< cubic cumulative

  /// Control points: positions and rotations are each laid on knots t0 + i*dt, the curve
  /// being valid on [t0 + (order/2 - 1) dt ... ] as fitFromSamples arranges.
  /// Prefer fitFromSamples; this constructor is for tests that need raw control points.
  SplineTrajectory(double t_start, double t_end, double knot_spacing_s, std::vector<Eigen::Vector3d> positions,
                   std::vector<Eigen::Quaterniond> rotations);

  /// Samples `reference` at the control times around [t_start, t_end] (it is called a few
  /// knots beyond both ends) and builds the spline; knot_spacing_s > 0.
  static SplineTrajectory fitFromSamples(const PoseFunction& reference, double t_start, double t_end,
                                         double knot_spacing_s);

  double startTime() const override { return t_start_; }
  double endTime() const override { return t_end_; }
  KinematicState evaluate(double t_s) const override;

  double knotSpacing() const { return dt_; }

 private:
  double t_start_;
  double t_end_;
  double dt_;
  std::vector<Eigen::Vector3d> positions_;     ///< control point j centred on t_start + (j - 2) dt
  std::vector<Eigen::Quaterniond> rotations_;  ///< control rotation j centred on t_start + (j - 1) dt
  std::vector<Eigen::Vector3d> rotation_deltas_;  ///< Log(R_{j-1}^T R_j), index j >= 1
};

/// Blending matrix M (k x k) of the uniform B-spline of order k: the basis weights of
/// control point i + s on segment i at fraction u are sum_n M(s, n) u^n.
Eigen::MatrixXd uniformBSplineBlendingMatrix(int order);
/// Cumulative form: M~(s, n) = sum_{r >= s} M(r, n).
Eigen::MatrixXd cumulativeBlendingMatrix(int order);

}  // namespace ssf::simulator
