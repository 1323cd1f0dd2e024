#pragma once
// A read sequence (ssf::datasets) as what an estimator and the runner take: the rig's
// calibration and the runner input of camera 0, with the ground-truth state on the
// IMU clock for ground-truth starts (benchmarking).
#include "ssf/datasets/sequence.h"
#include "ssf/estimator/calibration.h"
#include "ssf/estimator/runner.h"

namespace ssf {

/// Camera 0 and the IMU; throws InputError naming the folder when there is no camera.
RigCalibration rigCalibration(const Sequence& sequence);

/// Every frame of camera 0 (images loaded on demand), every IMU sample, and the
/// ground-truth state lookup (groundTruthStateAt at t_cam + td). The input refers to
/// `sequence`, which must outlive it. Throws InputError without a camera or IMU.
RunnerInput runnerInput(const Sequence& sequence);

}  // namespace ssf
