#pragma once
// The systematic part of a trajectory's per-pair motion error, which segment metrics
// (KITTI t_rel) accumulate and the per-pair mean absolute error hides. Over consecutive
// associated poses (k-1, k):
//   heading: the turn about the world's vertical axis, the z component of the rotation
//     vector of R_W(k) R_W(k-1)^T, for the estimate and the ground truth. Fitting
//     error = slope * truth + intercept tells an estimator that sees only part of each
//     turn (slope < 0) from one that adds a constant turn of its own (intercept != 0);
//   step length: |t_est| = gain * |t_gt| + offset for the translation between the poses,
//     and the ratio of the summed lengths (> 1: the path comes out too long).
// A learned estimator regressing toward the training mean shows gain < 1, offset > 0.
// Least-squares lines; a fit whose truth does not vary (a straight drive) is NaN.
#include <cstddef>
#include <vector>

#include "ssf/core/se3.h"

namespace ssf::evaluation {

struct LineFit {
  double slope = 0.0;
  double intercept = 0.0;
};

struct MotionBias {
  std::size_t pairs = 0;
  double heading_error_mean_deg = 0.0;  ///< [deg per pair] estimate turn - true turn
  double heading_error_std_deg = 0.0;   ///< [deg per pair]
  LineFit heading_error_vs_truth;       ///< error [deg] against the true turn [deg]
  double step_length_ratio = 0.0;       ///< sum |t_est| / sum |t_gt|
  LineFit step_length_vs_truth;         ///< |t_est| [m] against |t_gt| [m]
};

/// Over consecutive entries of two paired pose lists (ground truth, aligned estimate) of
/// equal length; fewer than 2 poses give pairs = 0 and NaN everywhere.
MotionBias motionBias(const std::vector<SE3>& T_W_B_gt, const std::vector<SE3>& T_W_B_est);

/// Least squares y = slope x + intercept; NaN when x does not vary.
LineFit fitLine(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace ssf::evaluation
