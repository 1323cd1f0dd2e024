// Shared pieces of the estimator makers (see estimator_parts.h).
#include "estimator_parts.h"

#include <ostream>

#include "ssf/core/input_error.h"
#include "ssf/estimator/msckf_config.h"
#include "ssf/estimator/optimizer/sliding_window_config.h"
#include "ssf/frontends/tracker_config.h"
#include "ssf/frontends/tracker_factory.h"

namespace ssf::pipeline_detail {

std::shared_ptr<TrackerObservationSource> makeKltSource(const EstimatorRequest& request, const RigCalibration& rig) {
  const FeatureTrackerOptions tracker_options = request.frontend_config.empty()
                                                    ? FeatureTrackerOptions{}
                                                    : loadFeatureTrackerOptions(request.frontend_config);
  if (request.log) {
    if (request.frontend_config.empty()) *request.log << "# feature tracker: built-in defaults\n";
    *request.log << "# effective feature tracker config\n" << toYaml(tracker_options);
  }
  return std::make_shared<TrackerObservationSource>(
      makeFeatureTracker(tracker_options, CameraModel(rig.camera.intrinsics)));
}

std::function<void(nlohmann::json&)> frontendStats(const std::shared_ptr<TrackerObservationSource>& source) {
  return [source](nlohmann::json& j) {
    const ObservationSourceStats& s = source->stats();
    j["frontend"] = {{"frames_tracked", s.frames},
                     {"mean_observations",
                      s.frames > 0 ? static_cast<double>(s.observations) / static_cast<double>(s.frames) : 0.0}};
  };
}

namespace {

/// The request's start; nullopt when it leaves it to the estimator's config.
std::optional<InitializationMode> requestedStart(const EstimatorRequest& request) {
  if (request.initialization.empty()) return std::nullopt;
  const std::optional<InitializationMode> mode = parseInitializationMode(request.initialization);
  if (!mode) throw InputError("", 0, "initialization", "'" + request.initialization + "' is not static, dynamic or auto");
  return mode;
}

}  // namespace

void requireStaticStart(const EstimatorRequest& request) {
  if (requestedStart(request) == InitializationMode::kDynamic) {
    throw InputError("", 0, "initialization",
                     request.name + " has no dynamic start (msckf, msckf-learned, optimizer-classical and "
                                    "optimizer-full do); use static, auto or ground-truth");
  }
}

MsckfEstimatorOptions msckfOptionsFor(const EstimatorRequest& request, const RigCalibration& rig) {
  MsckfEstimatorOptions msckf = ssf::msckfOptionsFor(rig);
  if (!request.estimator_config.empty()) applyMsckfConfig(request.estimator_config, msckf);
  if (const std::optional<InitializationMode> start = requestedStart(request)) msckf.initialization = *start;
  if (request.log) *request.log << "# effective MSCKF config\n" << msckfConfigYaml(msckf);
  return msckf;
}

optimizer::SlidingWindowOptions slidingWindowOptionsFor(const EstimatorRequest& request, const RigCalibration& rig,
                                                        optimizer::SlidingWindowMode mode) {
  // The hybrid window has no tracks for a dynamic start.
  if (mode == optimizer::SlidingWindowMode::kHybrid) requireStaticStart(request);
  optimizer::SlidingWindowOptions options = optimizer::slidingWindowOptionsFor(rig);
  if (!request.estimator_config.empty()) {
    options = optimizer::loadSlidingWindowOptions(request.estimator_config, options);
  }
  if (const std::optional<InitializationMode> start = requestedStart(request)) options.initialization = *start;
  options.mode = mode;
  options.name = request.name;
  if (request.log) *request.log << "# effective sliding-window config\n" << optimizer::toYaml(options);
  return options;
}

std::vector<std::string> measurementCsvRows(const std::vector<RelativePoseMeasurement>& measurements) {
  std::vector<std::string> rows = {relativePoseCsvHeader()};
  for (const RelativePoseMeasurement& m : measurements) rows.push_back(toCsvRow(m));
  return rows;
}

}  // namespace ssf::pipeline_detail
