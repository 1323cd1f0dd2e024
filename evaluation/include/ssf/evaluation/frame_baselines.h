#pragma once
// Honest baselines for the per-frame relative pose error (frame_relative_error.h),
// computed from a dataset alone, no estimator needed:
//  - constant velocity: the prediction for pair (k-1, k) is the *ground-truth* motion of
//    pair (k-2, k-1). An oracle motion prior (it reads the truth one frame late): what a
//    learned front end must beat to have learned more than "keep moving as before". The
//    first pair has no predecessor and counts as missing.
//  - gyro integration: R_{B(k-1) B(k)} from integrating the dataset's gyro (as delivered:
//    degraded when the condition degrades it) between the two frame times, zero bias,
//    with the estimators' own RK4 propagation (estimator/imu_propagation.h). Rotation only.
//    A missing IMU window is bridged by the linear interpolation of the readings on its
//    two sides, as propagation does across any gap; a pair the IMU does not bracket is
//    missing.
// IMU dead reckoning, the translation baseline, is an estimator (imu-dead-reckoning):
// score its trajectory with frameRelativeErrors.
#include <optional>
#include <vector>

#include "ssf/estimator/imu.h"
#include "ssf/core/se3.h"
#include "ssf/core/time.h"
#include "ssf/evaluation/frame_relative_error.h"

namespace ssf::evaluation {

/// One prediction per pair of `ground_truth_relative` (groundTruthRelativePoses).
std::vector<RelativeMotionEstimate> constantVelocityPredictions(
    const std::vector<std::optional<SE3>>& ground_truth_relative);

/// One prediction per consecutive pair of `frame_times_imu_ns` (frame times on the IMU
/// clock, i.e. t_cam + td), rotation only. `imu` must be strictly increasing in time.
std::vector<RelativeMotionEstimate> gyroIntegrationPredictions(const std::vector<ImuSample>& imu,
                                                               const std::vector<TimestampNs>& frame_times_imu_ns);

}  // namespace ssf::evaluation
