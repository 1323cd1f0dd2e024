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

/// The translation variance the bias state splits: max(base, floor) per axis [m²], before
/// correlation_frames and the missing-input scales.
Eigen::Vector3d learnedTranslationBaseVariance(const RelativePoseMeasurement& measurement,
                                               const LearnedResidualOptions& options);

/// With the translation-bias state (translation_bias_correlation_frames > 0): the
/// stationary std of the slow error b, sqrt(α · base) per axis [m] (α per axis, the slow
/// share), at most translation_bias_max_std_m when that is > 0.
Eigen::Vector3d learnedTranslationBiasStd(const RelativePoseMeasurement& measurement,
                                          const LearnedResidualOptions& options, const Eigen::Vector3d& alpha);

/// The variance the biased factor is whitened with: `variance` (effectiveLearnedVariance,
/// plus any rotation floors) with its translation entries times (1 − α).
Vector6d whiteLearnedVariance(const Vector6d& variance, const Eigen::Vector3d& alpha);

}  // namespace ssf::optimizer
