#pragma once
// Relative pose errors over pairs of poses (i, j):
//   E = (T_gt_i^-1 T_gt_j)^-1 (T_est_i^-1 T_est_j)
//   translation |t(E)| [m], rotation angle(E) [deg]  — evo_rpe's definition
//   (evo/core/metrics.py RPE: E = relative_se3(ref_i, ref_j)^-1 relative_se3(est_i, est_j)).
//
// Pair choices:
//  - consecutivePairs: (k-1, k) for every k — the paper's per-frame relative pose error
//    (Chen et al. 2019 report its mean absolute value, MAE; it equals
//    `evo_rpe --delta 1 --delta_unit f` whose "mean" and "rmse" we print).
//  - pairsByPath: evo's filter_pairs_by_path (evo/core/filters.py) on the given poses
//    (evo_rpe passes the aligned estimate, or the reference with --pairs_from_reference):
//      consecutive mode: walk the poses accumulating path length from pose 0; each time
//      it reaches >= delta the pose index is recorded and the length reset; pairs join
//      successive recorded indices. (evo records no index at pose 0, so the stretch
//      before the first recorded pose is not evaluated; kept for digit agreement.)
//      all-pairs mode: for every i, the j > i whose path length from i is closest to
//      delta, kept when within `tolerance_m` of it.
#include <cstddef>
#include <utility>
#include <vector>

#include "ssf/core/se3.h"
#include "ssf/evaluation/absolute_error.h"

namespace ssf::evaluation {

using IndexPairs = std::vector<std::pair<std::size_t, std::size_t>>;

IndexPairs consecutivePairs(std::size_t pose_count);
IndexPairs pairsByPath(const std::vector<SE3>& poses, double delta_m, bool all_pairs, double tolerance_m);

/// One entry per pair.
PoseErrorSeries relativeErrors(const std::vector<SE3>& ground_truth, const std::vector<SE3>& estimate,
                               const IndexPairs& pairs);

}  // namespace ssf::evaluation
