#include "ssf/estimator/optimizer/learned_residual_weighting.h"

#include <algorithm>
#include <cmath>

namespace ssf::optimizer {

double learnedFusionWeight(const RelativePoseMeasurement& measurement, const LearnedResidualOptions& options) {
  if (options.gate == LearnedResidualOptions::Gate::kNone) return 1.0;
  const double v = std::isfinite(measurement.visual_selection) ? std::clamp(measurement.visual_selection, 0.0, 1.0) : 1.0;
  return options.gate_min_weight + (1.0 - options.gate_min_weight) * std::pow(v, options.gate_exponent);
}

namespace {

Vector6d baseVariance(const RelativePoseMeasurement& measurement, const LearnedResidualOptions& options) {
  Vector6d base;
  const bool predicted = options.use_predicted_variance && measurement.has_predicted_variance &&
                         measurement.variance.allFinite() && (measurement.variance.array() > 0.0).all();
  if (predicted) {
    base = measurement.variance;
  } else {
    base << Eigen::Vector3d::Constant(options.configured_translation_variance),
        Eigen::Vector3d::Constant(options.configured_rotation_variance);
  }
  return base;
}

}  // namespace

Eigen::Vector3d learnedTranslationBaseVariance(const RelativePoseMeasurement& measurement,
                                               const LearnedResidualOptions& options) {
  return baseVariance(measurement, options).head<3>().cwiseMax(options.min_translation_variance);
}

Eigen::Vector3d learnedTranslationBiasStd(const RelativePoseMeasurement& measurement,
                                          const LearnedResidualOptions& options, const Eigen::Vector3d& alpha) {
  Eigen::Vector3d std_dev = alpha.cwiseProduct(learnedTranslationBaseVariance(measurement, options)).cwiseSqrt();
  if (options.translation_bias_max_std_m > 0.0) std_dev = std_dev.cwiseMin(options.translation_bias_max_std_m);
  return std_dev;
}

Vector6d whiteLearnedVariance(const Vector6d& variance, const Eigen::Vector3d& alpha) {
  Vector6d white = variance;
  white.head<3>() = white.head<3>().cwiseProduct(Eigen::Vector3d::Ones() - alpha);
  return white;
}

Vector6d effectiveLearnedVariance(const RelativePoseMeasurement& measurement, const LearnedResidualOptions& options,
                                  PairImu imu) {
  Vector6d base = baseVariance(measurement, options);
  if (imu == PairImu::kMeasured) base.head<3>() *= options.translation_correlation_frames;
  base.head<3>() = base.head<3>().cwiseMax(options.min_translation_variance);
  base.tail<3>() = base.tail<3>().cwiseMax(options.min_rotation_variance);
  double scale = 1.0 / learnedFusionWeight(measurement, options);
  if (measurement.image_missing) scale *= options.image_missing_variance_scale;
  if (measurement.imu_missing) scale *= options.imu_missing_variance_scale;
  return scale * base;
}

}  // namespace ssf::optimizer
