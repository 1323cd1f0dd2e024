#pragma once
// Pieces several estimator makers share (classical_estimators.cpp, learned_estimators.cpp):
// the KLT source, its statistics in the diagnostics, the options each estimator family
// reads from the calibration and then the request's YAML.
#include <memory>
#include <string>
#include <vector>

#include "ssf/estimator/msckf_estimator.h"
#include "ssf/estimator/optimizer/sliding_window_options.h"
#include "ssf/estimator/relative_pose_measurement.h"
#include "ssf/frontends/klt_observation_source.h"
#include "ssf/pipeline/estimator_registry.h"

namespace ssf::pipeline_detail {

/// The KLT tracker of the request's front-end YAML (built-in defaults without one).
std::shared_ptr<TrackerObservationSource> makeKltSource(const EstimatorRequest& request, const RigCalibration& rig);

/// Front-end statistics ("frontend" in the diagnostics JSON) of `source`.
std::function<void(nlohmann::json&)> frontendStats(const std::shared_ptr<TrackerObservationSource>& source);

/// Refuses a `dynamic` start for an estimator without one (`auto` and `static` pass).
void requireStaticStart(const EstimatorRequest& request);

/// The calibration's sensor values, then the request YAML's `msckf` section, then the
/// request's initialization.
MsckfEstimatorOptions msckfOptionsFor(const EstimatorRequest& request, const RigCalibration& rig);

/// The calibration's sensor values, then the YAML's `sliding_window` section; mode and
/// name follow the estimator.
optimizer::SlidingWindowOptions slidingWindowOptionsFor(const EstimatorRequest& request, const RigCalibration& rig,
                                                        optimizer::SlidingWindowMode mode);

/// Measurements as CSV rows, header first (BuiltEstimator::measurement_rows).
std::vector<std::string> measurementCsvRows(const std::vector<RelativePoseMeasurement>& measurements);

}  // namespace ssf::pipeline_detail
