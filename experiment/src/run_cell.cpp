// One cell of the grid, run or read from the cache (see run_cell.h).
#include "ssf/experiment/run_cell.h"

#include <algorithm>
#include <exception>
#include <fstream>

#include "ssf/datasets/atomic_output.h"
#include "ssf/datasets/trajectory.h"
#include "ssf/experiment/run_pipeline.h"

namespace ssf::experiment {
namespace {

bool finitePose(const StampedPose& p) {
  return p.T_W_B.translation().allFinite() && p.T_W_B.rotation().coeffs().allFinite();
}

/// Why a finished run's trajectory fails it ("never initialized", "diverged: ..."); empty when it does not.
std::string trajectoryProblem(const RunResult& run) {
  if (!run.diagnostics.initialized_at_ns || run.trajectory.empty()) return "never initialized";
  for (const StampedPose& pose : run.trajectory) {
    if (!finitePose(pose)) return "diverged: non-finite pose at t = " + formatNsAsSeconds(pose.t_ns) + " s";
  }
  return "";
}

void writeRecord(const RunSpec& run, const RunRecord& record) {
  nlohmann::json j;
  j["key"] = run.key;
  j["status"] = record.ok ? "ok" : "fail";
  j["reason"] = record.reason;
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
  request.initialize_from_ground_truth = experiment.initialize_from_ground_truth;
  if (!experiment.initialize_from_ground_truth) request.estimator.initialization = experiment.initialization;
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
    writeRecord(run, record);
    return record;
  }
  try {
    runAndWrite(run, experiment, dataset, pipelineRequest(run, experiment, progress), record);
  } catch (const std::exception& e) {
    record.ok = false;
    record.reason = e.what();
    record.diagnostics = nullptr;
  }
  writeRecord(run, record);
  return record;
}

}  // namespace ssf::experiment
