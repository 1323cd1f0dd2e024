#pragma once
// Association of an estimated trajectory with ground truth by timestamp.
//
// Every estimate pose is paired with the ground truth at the same time. With
// interpolation on (the default), the ground truth is interpolated between the two
// samples that bracket the estimate time: rotation by SLERP, translation linearly
// (SE3::interpolateDecoupled). Without it, the nearest ground-truth sample is taken
// when it is within `max_time_difference_s` (evo's `--t_max_diff`, default 0.01 s).
// Estimates outside the ground truth's coverage are dropped; when none is left the
// error says which time range each file covers and which unit was assumed.
#include <cstddef>
#include <string>
#include <vector>

#include "ssf/datasets/trajectory.h"
#include "ssf/core/se3.h"
#include "ssf/core/time.h"

namespace ssf::evaluation {

struct AssociationOptions {
  bool interpolate = true;             ///< interpolate ground truth at estimate times; false: nearest sample
  double max_time_difference_s = 0.01; ///< [s] nearest-sample tolerance; also how far an estimate may lie outside the ground truth's first/last stamp
  double max_interpolation_gap_s = 0.25;  ///< [s] do not interpolate across ground-truth gaps longer than this
  TimestampNs estimate_time_offset_ns = 0; ///< [ns] added to every estimate stamp before matching (t_gt = t_est + offset)
};

/// Where a trajectory came from, for error messages.
struct TrajectoryDescription {
  std::string name = "trajectory";  ///< usually the file path
  std::string time_unit = "nanoseconds";  ///< how its stamps were read, e.g. "seconds (TUM)"
};

/// Paired poses, in estimate time order; index k of every vector refers to the same instant.
struct Association {
  std::vector<TimestampNs> t_ns;        ///< [ns] estimate stamps (offset applied)
  std::vector<SE3> T_W_B_gt;            ///< ground truth at t_ns (interpolated or nearest)
  std::vector<SE3> T_W_B_est;           ///< estimate poses, unchanged
  std::vector<std::size_t> est_index;   ///< index of each pair's pose in the estimate trajectory
  std::size_t estimate_count = 0;       ///< poses in the estimate before association
  std::size_t ground_truth_count = 0;   ///< poses in the ground truth
  std::size_t size() const { return t_ns.size(); }
};

/// Throws InputError (file = the estimate's name, field "timestamp") when fewer than
/// two estimate poses can be matched, naming both time ranges and the units assumed.
/// Both trajectories must have strictly increasing stamps (readTrajectory ensures it).
Association associate(const Trajectory& ground_truth, const Trajectory& estimate, const AssociationOptions& options,
                      const TrajectoryDescription& ground_truth_description = {},
                      const TrajectoryDescription& estimate_description = {});

}  // namespace ssf::evaluation
