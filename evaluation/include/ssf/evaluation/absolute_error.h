#pragma once
// Absolute trajectory error (ATE) per pose, after alignment (alignment.h).
//   translation: |p_gt - p_est|                     [m]   (evo_ape --pose_relation trans_part)
//   rotation:    angle(R_gt^T R_est) = |Log(R_gt^T R_est)|  [deg] (evo_ape --pose_relation angle_deg)
// evo forms E = T_gt^-1 T_est; |t(E)| = |R_gt^T (p_est - p_gt)| is the same number.
#include <vector>

#include "ssf/core/se3.h"

namespace ssf::evaluation {

struct PoseErrorSeries {
  std::vector<double> translation_m;
  std::vector<double> rotation_deg;
};

/// One entry per pose; the lists must be paired (same length).
PoseErrorSeries absoluteErrors(const std::vector<SE3>& ground_truth, const std::vector<SE3>& estimate_aligned);

/// Cumulative travelled distance along the positions [m], 0 at the first pose.
std::vector<double> travelledDistances(const std::vector<SE3>& poses);

}  // namespace ssf::evaluation
