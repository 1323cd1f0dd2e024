#pragma once
// The per-frame relative pose error of `ssf compare` (evaluation/frame_relative_error.h)
// and its baselines computed from the datasets themselves (evaluation/frame_baselines.h):
// constant velocity (an oracle motion prior) and gyro integration of the condition's
// degraded gyro, once per dataset x condition x seed of the grid. IMU dead reckoning,
// the translation baseline, is the experiment's imu-dead-reckoning estimator.
#include <cstddef>
#include <string>
#include <vector>

#include "ssf/evaluation/frame_relative_error.h"
#include "ssf/experiment/datasets.h"
#include "ssf/experiment/experiment.h"
#include "ssf/experiment/grid.h"
#include "ssf/report/comparison.h"

namespace ssf::experiment {

/// Camera-0 frame times (camera clock) of the clean sequence: one per frame slot the runner feeds.
std::vector<TimestampNs> cameraFrameTimes(const Sequence& sequence);

/// The experiment's ground-truth association, with the camera-IMU offset td of cam0.
evaluation::FrameErrorOptions frameErrorOptions(const Experiment& experiment, const Sequence& sequence);

/// Baselines for every distinct (dataset, condition, seed) of `runs`, in run order, on up
/// to `jobs` threads. Never throws for a dataset problem: that cell's baselines are left
/// out and the problem is appended to `problems` (when given) for the caller to print.
std::vector<report::ComparisonBaseline> computeBaselines(const Experiment& experiment,
                                                         const std::vector<PreparedDataset>& datasets,
                                                         const std::vector<Trajectory>& ground_truth,
                                                         const std::vector<RunSpec>& runs, std::size_t jobs,
                                                         std::vector<std::string>* problems = nullptr);

}  // namespace ssf::experiment
