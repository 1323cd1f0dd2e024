// One cell of the grid, run or read from the cache (see run_cell.h).
#include "ssf/experiment/run_cell.h"

#include <algorithm>
#include <exception>
#include <fstream>

#include "ssf/datasets/atomic_output.h"
#include "ssf/datasets/trajectory.h"
#include "ssf/core/input_error.h"
#include "ssf/experiment/run_pipeline.h"

namespace ssf::experiment {
namespace {

bool finitePose(const StampedPose& p) {
  return p.T_W_B.translation().allFinite() && p.T_W_B.rotation().coeffs().allFinite();
}

/// Why a finished run's trajectory fails it ("never started: ...", "diverged: ..."); empty when it does not.
std::string trajectoryProblem(const RunResult& run) {
  const EstimatorDiagnostics& d = run.diagnostics;
  if (!d.initialized_at_ns) {
    return "never started: " + (d.not_started_reason.empty() ? "no start attempted" : d.not_started_reason);
  }
  if (run.trajectory.empty()) return "started, but wrote no pose";
  for (const StampedPose& pose : run.trajectory) {
    if (!finitePose(pose)) return "diverged: non-finite pose at t = " + formatNsAsSeconds(pose.t_ns) + " s";
  }
  return "";
}

/// How the run started and when: seconds from the first camera frame, on the IMU clock
/// the estimators stamp their first state with.
void recordStart(const EstimatorDiagnostics& d, const Sequence& sequence, RunRecord& record) {
  if (!d.initialized_at_ns) return;
  record.started = d.initialized_from_ground_truth ? kGroundTruthStart : d.start;
  const CameraStream& camera = sequence.cameras.front();
  const TimestampNs first = camera.frames.front().t_ns + camera.calibration.time_offset_ns;
  record.started_after_s = nsToSeconds(*d.initialized_at_ns - first);
}

void writeRecord(const RunSpec& run, const Experiment& experiment, const RunRecord& record) {
  nlohmann::json j;
  j["key"] = run.key;
  j["status"] = record.ok ? "ok" : "fail";
  j["reason"] = record.reason;
  const nlohmann::json null;
  j["start"] = {{"requested", experiment.starts[run.start]},
                {"how", record.started.empty() ? null : nlohmann::json(record.started)},
                {"after_first_frame_s", record.started_after_s ? nlohmann::json(*record.started_after_s) : null}};
  j["wall_time_s"] = record.wall_time_s;
  j["has_measurements"] = record.has_measurements;
  j["diagnostics"] = record.diagnostics;
  writeFileAtomically(run.dir / "result.json", [&](std::ostream& out) { out << j.dump(2) << "\n"; });
}

PipelineRequest pipelineRequest(const RunSpec& run, const Experiment& experiment,
                                const std::function<void(std::size_t, std::size_t)>& progress) {
  PipelineRequest request;
  request.estimator = experiment.estimators[run.estimator].request;
  request.degradation = run.degradation;
  const std::string& start = experiment.starts[run.start];
  request.initialize_from_ground_truth = start == kGroundTruthStart;
  if (!request.initialize_from_ground_truth) request.estimator.initialization = start;
  request.progress = progress;
  return request;
}

/// Runs the pipeline and writes trajectory, labels and measurements; throws what it throws.
void runAndWrite(const RunSpec& run, const Experiment& experiment, const PreparedDataset& dataset,
                 const PipelineRequest& request, RunRecord& record) {
  const Sequence& sequence = *dataset.sequence;
  const PipelineResult result = runPipeline(sequence, request);
  DiagnosticsSources sources;
  sources.dataset = dataset.folder.string();
  sources.degradation_source = "condition " + experiment.conditions[run.condition].name;
  record.diagnostics = runDiagnosticsJson(request, sources, sequence, result);
  record.wall_time_s = result.run.wall_time_s;
  record.reason = trajectoryProblem(result.run);
  recordStart(result.run.diagnostics, sequence, record);
  record.ok = record.reason.empty();
  // A non-finite pose is never written (writeTrajectory refuses it); the record says why.
  const Trajectory& trajectory = result.run.trajectory;
  if (std::all_of(trajectory.begin(), trajectory.end(), finitePose)) {
    writeTrajectory(trajectory, run.dir / "trajectory.tum", TrajectoryFormat::kTum);
  }
  if (run.degradation) writeLabelsCsv(result.labels, run.dir / "labels.csv");
  if (result.bundle.measurement_rows) {
    writeFileAtomically(run.dir / "measurements.csv", [&](std::ostream& out) {
      for (const std::string& row : result.bundle.measurement_rows()) out << row << "\n";
    });
    record.has_measurements = true;
  }
}

/// result.json's `start` (absent from records written before it was kept).
void readStart(const nlohmann::json& result, RunRecord& record) {
  const auto start = result.find("start");
  if (start == result.end() || !start->is_object()) return;
  const nlohmann::json how = start->value("how", nlohmann::json());
  const nlohmann::json after = start->value("after_first_frame_s", nlohmann::json());
  if (how.is_string()) record.started = how.get<std::string>();
  if (after.is_number()) record.started_after_s = after.get<double>();
}

}  // namespace

std::optional<RunRecord> loadCachedRun(const RunSpec& run) {
  std::ifstream in(run.dir / "result.json");
  if (!in) return std::nullopt;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    if (j.value("key", "") != run.key) return std::nullopt;
    RunRecord record;
    record.ok = j.at("status") == "ok";
    record.reason = j.value("reason", "");
    record.wall_time_s = j.value("wall_time_s", 0.0);
    record.has_measurements = j.value("has_measurements", false);
    record.diagnostics = j.at("diagnostics");
    readStart(j, record);
    record.cached = true;
    if (record.ok && !std::filesystem::exists(run.dir / "trajectory.tum")) return std::nullopt;
    return record;
  } catch (const std::exception&) {
    return std::nullopt;  // a damaged cache entry is redone
  }
}

RunRecord executeRun(const RunSpec& run, const Experiment& experiment, const PreparedDataset& dataset,
                     const std::function<void(std::size_t, std::size_t)>& progress) {
  std::filesystem::create_directories(run.dir);
  RunRecord record;
  if (!experiment.estimators[run.estimator].unavailable.empty()) {
    record.reason = experiment.estimators[run.estimator].unavailable;
    writeRecord(run, experiment, record);
    return record;
  }
  auto failed = [&record](const std::string& reason) {
    record.ok = false;
    record.reason = reason;
    record.diagnostics = nullptr;
  };
  try {
    runAndWrite(run, experiment, dataset, pipelineRequest(run, experiment, progress), record);
  } catch (const InputError& e) {
    // The pipeline refuses a start the estimator does not have (no dynamic start): it never started.
    failed(e.field() == "initialization" ? "never started: " + e.problem() : std::string(e.what()));
  } catch (const std::exception& e) {
    failed(e.what());
  }
  writeRecord(run, experiment, record);
  return record;
}

}  // namespace ssf::experiment
