#pragma once
// The paper's per-frame relative pose error, taken at the camera frame times
// (Chen et al., CVPR 2019: mean absolute error of the relative translation [m] and
// rotation [deg] of every frame pair; DESIGN §3 and §6).
//
// For consecutive camera frames (k-1, k) the relative motion is expressed in the
// previous body frame, T_rel = T_{W B(k-1)}^-1 T_{W B(k)} = T_{B(k-1) B(k)} (the network's
// target), for the estimate and for the ground truth alike. Errors per pair:
//   translation  e_t = |t_est - t_gt|                  [m]
//   rotation     e_r = angle(R_est^T R_gt)             [deg]
// (|t_est - t_gt| equals evo_rpe's |t(T_gt^-1 T_est)| for delta = 1 frame, so the numbers
// match the `frame_to_frame` metric of evaluate.h when no frame is missing.)
//
// Unlike the `frame_to_frame` metric, which pairs consecutive *associated* poses, every
// frame pair of the camera stream is a sample here: a pair whose estimate is absent at
// either end (the estimator lost track, reset, or had not initialized) is counted as
// missing and reported, not bridged by a longer pair. Pairs the ground truth does not
// cover are not samples at all (no truth to score against).
//
// A prediction may carry only one part (gyro integration predicts rotation alone): the
// other part is then "not estimated" for the whole series, which is different from a
// pair that is missing.
//
// Time: estimates are stamped on the camera clock, ground truth (and the IMU) on the IMU
// clock, t_imu = t_cam + td. Ground truth is interpolated at t_cam + td as association.h
// does; an estimate pose is the trajectory's pose nearest in time within a tolerance.
#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ssf/datasets/trajectory.h"
#include "ssf/core/se3.h"
#include "ssf/core/time.h"
#include "ssf/evaluation/association.h"
#include "ssf/evaluation/statistics.h"

namespace ssf::evaluation {

/// A predicted relative motion T_{B(k-1) B(k)} of one frame pair; either part may be absent.
struct RelativeMotionEstimate {
  std::optional<Eigen::Vector3d> t_prev_curr;     ///< [m] position of B(k) in B(k-1)
  std::optional<Eigen::Quaterniond> q_prev_curr;  ///< rotation R_{B(k-1) B(k)}

  static RelativeMotionEstimate fromPose(const SE3& T_prev_curr) { return {T_prev_curr.translation(), T_prev_curr.rotation()}; }
};

/// |t_est - t_gt| [m].
double relativeTranslationError(const Eigen::Vector3d& t_gt, const Eigen::Vector3d& t_est);
/// angle(R_est^T R_gt) [deg], in [0, 180].
double relativeRotationErrorDeg(const Eigen::Quaterniond& q_gt, const Eigen::Quaterniond& q_est);

/// T_{k-1}^-1 T_k for k = 1 .. n-1 (n - 1 entries, none for n < 2); nullopt where either pose is.
std::vector<std::optional<SE3>> consecutiveRelativePoses(const std::vector<std::optional<SE3>>& poses);

struct FrameErrorOptions {
  TimestampNs time_offset_ns = 0;        ///< [ns] td: the ground truth is looked up at t_cam + td
  AssociationOptions ground_truth;       ///< interpolation of the ground truth (its estimate_time_offset_ns is ignored; td is above)
  double estimate_tolerance_s = 0.001;   ///< [s] an estimate pose belongs to a frame time within this
};

/// The pose of `trajectory` at each of `times_ns` shifted by `time_offset_ns`, found as
/// association.h pairs poses (interpolated or nearest within the options' tolerance);
/// nullopt where the trajectory does not cover a time.
std::vector<std::optional<SE3>> posesAtTimes(const Trajectory& trajectory, const std::vector<TimestampNs>& times_ns,
                                             TimestampNs time_offset_ns, const AssociationOptions& options);

/// Ground-truth T_{B(k-1) B(k)} of every consecutive pair of camera frame times (camera clock).
std::vector<std::optional<SE3>> groundTruthRelativePoses(const Trajectory& ground_truth,
                                                         const std::vector<TimestampNs>& frame_times_ns,
                                                         const FrameErrorOptions& options);

struct FrameRelativeErrorSummary {
  std::size_t pairs = 0;                ///< frame pairs with ground truth (the samples)
  std::size_t missing_translation = 0;  ///< of them, without an estimated translation
  std::size_t missing_rotation = 0;     ///< of them, without an estimated rotation
  bool has_translation = true;          ///< false: the source does not estimate translation at all
  bool has_rotation = true;             ///< false: the source does not estimate rotation at all
  ErrorStatistics translation_m;        ///< [m] over the pairs with an estimate (mean = paper MAE)
  ErrorStatistics rotation_deg;         ///< [deg]
};

struct FrameRelativeErrors {
  /// Per pair with ground truth, in frame order: index k of the pair's end frame.
  std::vector<std::size_t> frame_index;
  std::vector<std::optional<double>> translation_m;  ///< nullopt: missing (or not estimated)
  std::vector<std::optional<double>> rotation_deg;
  FrameRelativeErrorSummary summary;
};

/// Scores one prediction per frame pair against the ground truth of the same pairs
/// (same length; a pair whose ground truth is nullopt is skipped). `has_translation` /
/// `has_rotation` say whether the source estimates that part at all. Throws
/// std::invalid_argument for lists of different lengths.
FrameRelativeErrors scoreRelativeMotions(const std::vector<std::optional<SE3>>& ground_truth,
                                         const std::vector<RelativeMotionEstimate>& predicted,
                                         bool has_translation = true, bool has_rotation = true);

/// An estimated trajectory (camera clock) scored at the camera frame times.
FrameRelativeErrors frameRelativeErrors(const Trajectory& ground_truth, const Trajectory& estimate,
                                        const std::vector<TimestampNs>& frame_times_ns,
                                        const FrameErrorOptions& options = {});

}  // namespace ssf::evaluation
