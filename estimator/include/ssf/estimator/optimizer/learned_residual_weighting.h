#pragma once
// The weight of a learned relative-pose residual: the formula is documented on
// LearnedResidualOptions (sliding_window_options.h).
#include "ssf/estimator/optimizer/sliding_window_options.h"
#include "ssf/estimator/relative_pose_measurement.h"

namespace ssf::optimizer {

/// Fusion gate w in [gate_min_weight, 1] from the mask selection rates.
double learnedFusionWeight(const RelativePoseMeasurement& measurement, const LearnedResidualOptions& options);

/// Effective tangent variance σ² ([rho; phi] order) the residual is whitened with.
Vector6d effectiveLearnedVariance(const RelativePoseMeasurement& measurement, const LearnedResidualOptions& options);

}  // namespace ssf::optimizer
