#include "compare_runs.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <fstream>
#include <system_error>

#include "compare_hash.h"
#include "run_pipeline.h"
#include "ssf/datasets/atomic_output.h"
#include "ssf/datasets/trajectory.h"

namespace ssf::cli {
namespace {

bool appliesTo(const ConditionSpec& condition, const DatasetSpec& dataset) {
  auto contains = [](const std::vector<std::string>& list, const std::string& value) {
    for (const std::string& item : list) {
      if (item == value) return true;
    }
    return false;
  };
  if (!condition.datasets.empty() && !contains(condition.datasets, dataset.name)) return false;
  if (!condition.profiles.empty() && !contains(condition.profiles, dataset.profile)) return false;
  return true;
}

std::string runKey(const Experiment& experiment, const PreparedDataset& dataset, const RunSpec& run,
                   const std::string& build_identity) {
  const EstimatorRequest& request = experiment.estimators[run.estimator].request;
  StableHash hash;
  hash.add("run-v1").add(build_identity).add(dataset.key);
  hash.add(run.degradation ? toYaml(*run.degradation) : "clean");
  hash.add(request.name);
  // The shipped weights count by content too: retrained models must not reuse old runs.
  const std::string model = request.model.empty() ? defaultModelFile(request.name) : request.model;
  for (const std::string* file : {&model, &request.estimator_config, &request.frontend_config}) {
    if (file->empty()) {
      hash.add("<default>");
    } else {
      hash.addFileContents(*file);
    }
  }
  hash.add(experiment.initialize_from_ground_truth ? "init ground-truth" : "init " + experiment.initialization);
  return hash.hex();
}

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

}  // namespace

std::string buildIdentity() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return "unknown build";
  const auto size = std::filesystem::file_size(exe, ec);
  const auto mtime = std::filesystem::last_write_time(exe, ec).time_since_epoch().count();
  return exe.string() + " " + std::to_string(size) + " " + std::to_string(mtime);
}

std::vector<RunSpec> planRuns(const Experiment& experiment, const std::vector<PreparedDataset>& datasets,
                              const std::filesystem::path& runs_dir, const std::string& build_identity) {
  std::vector<RunSpec> runs;
  for (std::size_t d = 0; d < experiment.datasets.size(); ++d) {
    if (!datasets[d].sequence) continue;
    const std::size_t frames = datasets[d].sequence->cameras.front().frames.size();
    for (std::size_t c = 0; c < experiment.conditions.size(); ++c) {
      const ConditionSpec& condition = experiment.conditions[c];
      if (!appliesTo(condition, experiment.datasets[d])) continue;
      for (std::size_t e = 0; e < experiment.estimators.size(); ++e) {
        // A clean run does not depend on the degradation seed: run it once.
        const std::size_t seed_count = condition.degradation ? experiment.seeds.size() : 1;
        for (std::size_t s = 0; s < seed_count; ++s) {
          RunSpec run;
          run.dataset = d;
          run.condition = c;
          run.estimator = e;
          run.seed = experiment.seeds[s];
          run.degradation = condition.degradation;
          if (run.degradation) run.degradation->seed = run.seed;
          run.frames = frames;
          run.key = runKey(experiment, datasets[d], run, build_identity);
          run.dir = runs_dir / run.key;
          runs.push_back(std::move(run));
        }
      }
    }
  }
  return runs;
}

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
  const Sequence& sequence = *dataset.sequence;
  PipelineRequest request;
  request.estimator = experiment.estimators[run.estimator].request;
  request.degradation = run.degradation;
  request.initialize_from_ground_truth = experiment.initialize_from_ground_truth;
  if (!experiment.initialize_from_ground_truth) request.estimator.initialization = experiment.initialization;
  request.progress = progress;

  RunRecord record;
  if (!experiment.estimators[run.estimator].unavailable.empty()) {
    record.reason = experiment.estimators[run.estimator].unavailable;
    writeRecord(run, record);
    return record;
  }
  try {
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
  } catch (const std::exception& e) {
    record.ok = false;
    record.reason = e.what();
    record.diagnostics = nullptr;
  }
  writeRecord(run, record);
  return record;
}

}  // namespace ssf::cli
