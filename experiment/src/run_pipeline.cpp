// The shared run pipeline (see run_pipeline.h).
#include "ssf/experiment/run_pipeline.h"

#include <memory>
#include <utility>

#include <opencv2/core/mat.hpp>

#include "ssf/datasets/image_view.h"
#include "ssf/degradations/degraded_sequence.h"
#include "ssf/core/input_error.h"
#include "ssf/experiment/texture_check.h"
#include "ssf/pipeline/ground_truth_state.h"
#include "ssf/pipeline/sequence_input.h"

namespace ssf::experiment {

PipelineResult runPipeline(const Sequence& sequence, const PipelineRequest& request) {
  if (sequence.cameras.empty()) throw InputError(sequence.root, 0, "", "dataset has no camera");
  if (sequence.imu.empty()) throw InputError(sequence.root, 0, "", "dataset has no IMU samples");
  if (request.initialize_from_ground_truth && sequence.ground_truth.empty()) {
    throw InputError(sequence.root, 0, "", "--init ground-truth needs ground truth, and the dataset has none");
  }

  PipelineResult result;
  std::unique_ptr<DegradedSequence> degraded;  // outlives `input`, whose loader refers to it
  RunnerInput input;
  if (request.degradation) {
    degraded = std::make_unique<DegradedSequence>(sequence, *request.degradation);
    input = degraded->runnerInput(0);
    result.labels = degraded->labels();
  } else {
    input = runnerInput(sequence);
  }
  // Ground truth is on the IMU clock: t_imu = t_cam + td.
  const TimestampNs td = sequence.cameras.front().calibration.time_offset_ns;
  const std::vector<GroundTruthState>& gt = sequence.ground_truth;
  input.ground_truth_state = [&gt, td](TimestampNs t_cam) { return groundTruthStateAt(gt, t_cam + td); };

  // Blank frames are counted on the way (a warning, not an error: the IMU still runs).
  std::size_t textureless = 0;
  input.load_image = [load = std::move(input.load_image), &textureless](const FrameSlot& slot) {
    Image image = load(slot);
    if (lacksTexture(image)) ++textureless;
    return image;
  };

  result.bundle = makeEstimator(request.estimator, rigCalibration(sequence));
  if (!request.measurements_output.empty() && !result.bundle.measurement_rows) {
    throw InputError(request.measurements_output, 0, "--measurements", request.estimator.name + " has no learned front end");
  }
  RunnerOptions runner;
  runner.initialize_from_ground_truth = request.initialize_from_ground_truth;
  runner.progress = request.progress;
  result.run = runEstimator(*result.bundle.estimator, input, runner);
  result.frames_textureless = textureless;
  return result;
}

nlohmann::json runDiagnosticsJson(const PipelineRequest& request, const DiagnosticsSources& sources,
                                  const Sequence& sequence, const PipelineResult& result) {
  const EstimatorDiagnostics& d = result.run.diagnostics;
  nlohmann::json j;
  j["estimator"] = request.estimator.name;
  j["dataset"] = sources.dataset;
  j["sequence"] = sequence.name;
  // Benchmarking shortcut: the estimator did not have to initialize itself.
  j["initialized_from_ground_truth"] = d.initialized_from_ground_truth;
  j["initialization"] = d.initialized_from_ground_truth ? "ground-truth (benchmarking, not a real start)" : d.start;
  j["initialized"] = d.initialized_at_ns.has_value();
  if (!d.initialized_at_ns) j["not_started_reason"] = d.not_started_reason;
  j["initialized_at_s"] = d.initialized_at_ns ? nlohmann::json(nsToSeconds(*d.initialized_at_ns)) : nlohmann::json();
  if (request.degradation) {
    j["degradation"] = {{"source", sources.degradation_source},
                        {"seed", request.degradation->seed},
                        {"yaml", toYaml(*request.degradation)}};
  } else {
    j["degradation"] = nullptr;
  }
  j["imu_samples"] = d.imu_samples;
  j["frames"] = d.frames;
  j["frames_missing"] = d.frames_missing;
  j["frames_textureless"] = result.frames_textureless;  // blank or constant images (texture_check.h)
  j["poses"] = result.run.trajectory.size();
  j["wall_time_s"] = result.run.wall_time_s;
  j["frames_per_second"] =
      result.run.wall_time_s > 0 ? static_cast<double>(d.frames) / result.run.wall_time_s : 0.0;
  j["failures"] = d.failures.size();
  nlohmann::json events = nlohmann::json::array();
  for (const FailureEvent& f : d.failures) {
    events.push_back({{"t_ns", f.t_ns}, {"t_s", nsToSeconds(f.t_ns)}, {"reason", f.reason}});
  }
  j["failure_events"] = events;
  j["counters"] = d.counters;
  j["timings_ms"] = d.timings_ms;
  if (result.bundle.add_diagnostics) result.bundle.add_diagnostics(j);
  return j;
}

}  // namespace ssf::experiment
