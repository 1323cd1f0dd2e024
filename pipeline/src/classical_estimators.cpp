// The estimators every build has: msckf, imu-dead-reckoning, optimizer-classical and
// hybrid-replay (the hybrid window fed recorded learned measurements, no libtorch).
#include "builtin_estimators.h"
#include "estimator_parts.h"

#include "ssf/estimator/dead_reckoning.h"
#include "ssf/core/input_error.h"
#include "ssf/estimator/optimizer/replayed_relative_pose_source.h"
#include "ssf/estimator/optimizer/sliding_window_estimator.h"
#include "ssf/evaluation/relative_pose_csv.h"

namespace ssf::pipeline_detail {
namespace {

BuiltEstimator makeDeadReckoning(const EstimatorRequest& request, const RigCalibration& rig) {
  requireStaticStart(request);
  DeadReckoningOptions options;
  options.noise = rig.imu.noise;
  options.time_offset_ns = rig.camera.time_offset_ns;
  BuiltEstimator built;
  built.estimator = std::make_unique<ImuDeadReckoning>(options);
  return built;
}

BuiltEstimator makeMsckf(const EstimatorRequest& request, const RigCalibration& rig) {
  auto source = makeKltSource(request, rig);
  BuiltEstimator built;
  built.estimator = std::make_unique<MsckfEstimator>(msckfOptionsFor(request, rig),
                                                     [source](const FrameInput& frame) { return (*source)(frame); });
  built.add_diagnostics = frontendStats(source);
  return built;
}

/// IMU preintegration + inverse-depth reprojection of the KLT tracks.
BuiltEstimator makeOptimizerClassical(const EstimatorRequest& request, const RigCalibration& rig) {
  auto source = makeKltSource(request, rig);
  BuiltEstimator built;
  built.estimator = std::make_unique<optimizer::SlidingWindowEstimator>(
      slidingWindowOptionsFor(request, rig, optimizer::SlidingWindowMode::kClassical), nullptr,
      [source](const FrameInput& frame) { return (*source)(frame); });
  built.add_diagnostics = frontendStats(source);
  return built;
}

/// Torch-free re-runs and tuning of the hybrid on exactly what a network said
/// (`ssf run -e hybrid-soft --measurements M.csv` records it).
BuiltEstimator makeHybridReplay(const EstimatorRequest& request, const RigCalibration& rig) {
  if (request.replay_measurements.empty()) {
    throw InputError("", 0, "--replay-measurements", "hybrid-replay needs the recorded measurements CSV");
  }
  auto source = std::make_shared<optimizer::ReplayedRelativePoseSource>(
      optimizer::markPredictedVariances(evaluation::readRelativePoseCsv(request.replay_measurements)));
  auto estimator = std::make_unique<optimizer::SlidingWindowEstimator>(
      slidingWindowOptionsFor(request, rig, optimizer::SlidingWindowMode::kHybrid), source);
  const optimizer::SlidingWindowEstimator* window = estimator.get();
  BuiltEstimator built;
  built.estimator = std::move(estimator);
  const std::string file = request.replay_measurements;
  built.add_diagnostics = [source, window, file](nlohmann::json& j) {
    j["learned"] = {{"replayed_from", file}, {"measurements", window->learnedMeasurements().size()},
                    {"unmatched_frames", source->unmatched()}};
  };
  built.measurement_rows = [window] { return measurementCsvRows(window->learnedMeasurements()); };
  return built;
}

}  // namespace

void registerClassicalEstimators(EstimatorRegistry& registry) {
  registry.add("msckf", makeMsckf);
  registry.add("imu-dead-reckoning", makeDeadReckoning);
  registry.add("optimizer-classical", makeOptimizerClassical);
  registry.add("hybrid-replay", makeHybridReplay);
}

}  // namespace ssf::pipeline_detail
