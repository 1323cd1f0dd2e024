// One place that knows every estimator (see estimator_factory.h).
#include "estimator_factory.h"

#include <iostream>

#include "ssf/estimator/dead_reckoning.h"
#include "ssf/estimator/input_error.h"
#include "ssf/estimator/msckf_estimator.h"
#include "ssf/frontends/klt_observation_source.h"
#include "ssf/frontends/tracker_config.h"
#include "ssf/frontends/tracker_factory.h"

namespace ssf::cli {
namespace {

EstimatorBundle makeDeadReckoning(const Sequence& sequence) {
  const CameraCalibration& camera = sequence.cameras.front().calibration;
  DeadReckoningOptions dr;
  dr.noise = sequence.imu_calibration.noise;
  dr.time_offset_ns = camera.time_offset_ns;
  EstimatorBundle bundle;
  bundle.estimator = std::make_unique<ImuDeadReckoning>(dr);
  return bundle;
}

std::shared_ptr<TrackerObservationSource> makeKltSource(const EstimatorRequest& request, const Sequence& sequence) {
  const CameraCalibration& camera = sequence.cameras.front().calibration;
  const FeatureTrackerOptions tracker_options = request.frontend_config.empty()
                                                    ? FeatureTrackerOptions{}
                                                    : loadFeatureTrackerOptions(request.frontend_config);
  if (request.verbose) {
    if (request.frontend_config.empty()) std::cout << "# feature tracker: built-in defaults\n";
    std::cout << "# effective feature tracker config\n" << toYaml(tracker_options);
  }
  return std::make_shared<TrackerObservationSource>(makeFeatureTracker(tracker_options, CameraModel(camera.intrinsics)));
}

void addFrontendStats(const std::shared_ptr<TrackerObservationSource>& source, EstimatorBundle& bundle) {
  bundle.add_diagnostics = [source](nlohmann::json& j) {
    const ObservationSourceStats& s = source->stats();
    j["frontend"] = {{"frames_tracked", s.frames},
                     {"mean_observations",
                      s.frames > 0 ? static_cast<double>(s.observations) / static_cast<double>(s.frames) : 0.0}};
  };
}

MsckfEstimatorOptions msckfOptionsFor(const Sequence& sequence) {
  const CameraCalibration& camera = sequence.cameras.front().calibration;
  MsckfEstimatorOptions msckf;
  msckf.filter.imu_noise = sequence.imu_calibration.noise;
  msckf.filter.T_B_C = camera.T_B_C;
  msckf.filter.time_offset_s = nsToSeconds(camera.time_offset_ns);
  msckf.filter.focal_length_px = 0.5 * (camera.intrinsics.fx + camera.intrinsics.fy);
  return msckf;
}

EstimatorBundle makeMsckf(const EstimatorRequest& request, const Sequence& sequence) {
  auto source = makeKltSource(request, sequence);
  EstimatorBundle bundle;
  bundle.estimator = std::make_unique<MsckfEstimator>(msckfOptionsFor(sequence),
                                                      [source](const FrameInput& frame) { return (*source)(frame); });
  addFrontendStats(source, bundle);
  return bundle;
}

}  // namespace

const std::vector<std::string>& estimatorNames() {
  static const std::vector<std::string> names = {
      "msckf",
      "imu-dead-reckoning",
  };
  return names;
}

EstimatorBundle makeEstimator(const EstimatorRequest& request, const Sequence& sequence) {
  if (sequence.cameras.empty()) throw InputError("", 0, "estimator", "the dataset has no camera");
  if (request.name == "imu-dead-reckoning") return makeDeadReckoning(sequence);
  if (request.name == "msckf") return makeMsckf(request, sequence);
  throw InputError("", 0, "estimator", "unknown estimator '" + request.name + "'");
}

}  // namespace ssf::cli
