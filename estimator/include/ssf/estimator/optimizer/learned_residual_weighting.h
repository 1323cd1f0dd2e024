#pragma once
// The weight of a learned relative-pose residual: the formula is documented on
// LearnedResidualOptions (sliding_window_options.h).
#include "ssf/estimator/optimizer/sliding_window_options.h"
#include "ssf/estimator/relative_pose_measurement.h"

namespace ssf::optimizer {

/// Fusion gate w in [gate_min_weight, 1] from the mask selection rates.
double learnedFusionWeight(const RelativePoseMeasurement& measurement, const LearnedResidualOptions& options);

/// Whether the IMU measured the frame pair: a complete window, neither bridged nor gated.
/// Only such pairs get translation_correlation_frames: elsewhere the network is the
/// measurement of the pair's motion.
enum class PairImu { kMeasured, kNotMeasured };

/// Effective tangent variance σ² ([rho; phi] order) the residual is whitened with.
Vector6d effectiveLearnedVariance(const RelativePoseMeasurement& measurement, const LearnedResidualOptions& options,
                                  PairImu imu);

}  // namespace ssf::optimizer
