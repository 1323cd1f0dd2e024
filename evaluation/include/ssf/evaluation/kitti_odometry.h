#pragma once
// KITTI odometry metric, as the devkit's evaluate_odometry.cpp defines it
// (Geiger et al., CVPR 2012; devkit_odometry, cpp/evaluate_odometry.cpp):
//  - trajectoryDistances: cumulative ground-truth path length, accumulated in float.
//  - start frames every `step_frames` (devkit: 10, "every second" at 10 Hz).
//  - lastFrameFromSegmentLength: the first frame i >= first with
//    dist[i] > dist[first] + len (strictly greater; float compare); no such frame: skip.
//  - pose_error = (P_est_first^-1 P_est_last)^-1 (P_gt_first^-1 P_gt_last)
//  - rotationError = acos(clamp(0.5 (trace(R_err) - 1), -1, 1))   [rad]
//    translationError = |t_err|                                      [m]
//    each divided by len (the nominal length, not the actual path length).
//  - the sequence's numbers are the plain means over all (start, length) segments;
//    t_rel [%] = 100 * mean(t_err / len), r_rel [deg/100 m] = 100 * 180/pi * mean(r_err / len).
// The distances are float on purpose: which frame ends a segment depends on it, and the
// devkit's choice of end frame is what we must reproduce. Errors are computed in double
// (the devkit's Matrix is double; it then stores float), so results agree to ~1e-6 relative.
#include <cstddef>
#include <vector>

#include "ssf/core/se3.h"

namespace ssf::evaluation {

struct KittiOptions {
  std::vector<double> segment_lengths_m = {100, 200, 300, 400, 500, 600, 700, 800};  ///< [m] devkit's lengths; shorten for short sequences
  std::size_t step_frames = 10;  ///< [frames] a segment starts every this many frames (devkit: 10)
};

struct KittiSegment {
  std::size_t first_frame = 0;
  std::size_t last_frame = 0;
  double length_m = 0.0;                ///< [m] nominal segment length
  double translation_error = 0.0;       ///< [m/m] |t_err| / len
  double rotation_error_rad_per_m = 0.0;  ///< [rad/m] angle(R_err) / len
};

struct KittiLengthSummary {
  double length_m = 0.0;
  std::size_t segment_count = 0;
  double t_rel_percent = 0.0;        ///< [%] mean over segments of this length
  double r_rel_deg_per_100m = 0.0;   ///< [deg/100 m]
};

struct KittiResult {
  std::vector<KittiSegment> segments;
  std::vector<KittiLengthSummary> per_length;  ///< one per configured length with segments
  double t_rel_percent = 0.0;       ///< [%] NaN when no segment fits
  double r_rel_deg_per_100m = 0.0;  ///< [deg/100 m] NaN when no segment fits
};

/// Paired poses (ground truth and estimate, same length, frame by frame).
KittiResult kittiOdometryErrors(const std::vector<SE3>& ground_truth, const std::vector<SE3>& estimate,
                                const KittiOptions& options = {});

}  // namespace ssf::evaluation
