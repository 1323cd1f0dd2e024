// `ssf run --estimator NAME DATASET --out traj.txt
//   [--degrade PRESET | --degrade-config FILE] [--seed N] [--init static|ground-truth]
//   [--frontend-config FILE] [--diagnostics diag.json]`
// Runs one estimator over a dataset (optionally degraded on the fly, without copying
// images) and writes the body trajectory at every frame after initialization as TUM,
// plus a diagnostics JSON: timings, feature counts, failures with time and reason,
// and whether the run started from ground truth (a benchmarking shortcut, flagged in
// the JSON and on stdout). Both files are written atomically.
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/core/mat.hpp>

#include "commands.h"
#include "estimator_factory.h"
#include "ground_truth_lookup.h"
#include "progress.h"
#include "ssf/datasets/atomic_output.h"
#include "ssf/datasets/dataset.h"
#include "ssf/datasets/trajectory.h"
#include "ssf/degradations/degradation_config.h"
#include "ssf/degradations/degraded_sequence.h"
#include "ssf/estimator/input_error.h"
#include "ssf/estimator/runner.h"

namespace ssf::cli {
namespace {

struct RunOptions {
  std::string estimator;                ///< msckf | imu-dead-reckoning
  std::string dataset;                  ///< EuRoC ASL or KITTI raw folder
  std::string output;                   ///< TUM trajectory file
  std::string degrade_preset;           ///< none | vision | all; empty = no degradation
  std::string degrade_config;           ///< degradation YAML; empty = none
  std::optional<std::uint64_t> seed;    ///< overrides the degradation config's seed
  std::string init = "static";          ///< static | ground-truth
  std::string frontend_config;          ///< feature tracker YAML; empty = built-in defaults
  std::string diagnostics;              ///< diagnostics JSON; empty = not written
  std::string model;                    ///< learned model file; empty = shipped default
  std::string estimator_config;         ///< estimator YAML; empty = defaults
  std::string measurements;             ///< per-frame learned measurements CSV; empty = not written
};

Image toImage(cv::Mat mat) {
  auto pixels = std::make_shared<cv::Mat>(std::move(mat));
  Image image;
  image.width = pixels->cols;
  image.height = pixels->rows;
  image.channels = pixels->channels();
  image.stride = pixels->step[0];
  image.data = pixels->data;
  image.owner = pixels;
  return image;
}

/// Runner input straight from the clean sequence's camera 0.
RunnerInput cleanInput(const Sequence& sequence) {
  RunnerInput input;
  input.imu = sequence.imu;
  const CameraStream& camera = sequence.cameras.front();
  for (std::size_t i = 0; i < camera.frames.size(); ++i) {
    FrameSlot slot;
    slot.t_ns = camera.frames[i].t_ns;
    slot.index = i;
    input.frames.push_back(slot);
  }
  input.load_image = [&camera](const FrameSlot& slot) { return toImage(camera.loadImage(slot.index)); };
  return input;
}

std::optional<DegradationConfig> degradationConfig(const RunOptions& options) {
  std::optional<DegradationConfig> config;
  if (!options.degrade_config.empty()) {
    config = loadDegradationConfig(options.degrade_config);
  } else if (!options.degrade_preset.empty()) {
    config = degradationPreset(options.degrade_preset);
  }
  if (config && options.seed) config->seed = *options.seed;
  return config;
}

nlohmann::json diagnosticsJson(const RunOptions& options, const Sequence& sequence,
                               const std::optional<DegradationConfig>& degradation, const RunResult& result,
                               const EstimatorBundle& bundle) {
  const EstimatorDiagnostics& d = result.diagnostics;
  nlohmann::json j;
  j["estimator"] = options.estimator;
  j["dataset"] = options.dataset;
  j["sequence"] = sequence.name;
  // Benchmarking shortcut: the estimator did not have to initialize itself.
  j["initialized_from_ground_truth"] = d.initialized_from_ground_truth;
  j["initialization"] = d.initialized_from_ground_truth ? "ground-truth (benchmarking, not a real start)" : "static";
  j["initialized"] = d.initialized_at_ns.has_value();
  j["initialized_at_s"] = d.initialized_at_ns ? nlohmann::json(nsToSeconds(*d.initialized_at_ns)) : nlohmann::json();
  if (degradation) {
    j["degradation"] = {{"source", options.degrade_config.empty() ? "preset " + options.degrade_preset
                                                                  : options.degrade_config},
                        {"seed", degradation->seed},
                        {"yaml", toYaml(*degradation)}};
  } else {
    j["degradation"] = nullptr;
  }
  j["imu_samples"] = d.imu_samples;
  j["frames"] = d.frames;
  j["frames_missing"] = d.frames_missing;
  j["poses"] = result.trajectory.size();
  j["wall_time_s"] = result.wall_time_s;
  j["frames_per_second"] = result.wall_time_s > 0 ? static_cast<double>(d.frames) / result.wall_time_s : 0.0;
  j["failures"] = d.failures.size();
  nlohmann::json events = nlohmann::json::array();
  for (const FailureEvent& f : d.failures) {
    events.push_back({{"t_ns", f.t_ns}, {"t_s", nsToSeconds(f.t_ns)}, {"reason", f.reason}});
  }
  j["failure_events"] = events;
  j["counters"] = d.counters;
  j["timings_ms"] = d.timings_ms;
  if (bundle.add_diagnostics) bundle.add_diagnostics(j);
  return j;
}

int runRun(const RunOptions& options) {
  if (!std::filesystem::exists(options.dataset)) {
    throw InputError(options.dataset, 0, "", "dataset folder does not exist");
  }
  const std::optional<DegradationConfig> degradation = degradationConfig(options);
  Sequence sequence = readDataset(options.dataset);
  if (sequence.cameras.empty()) throw InputError(options.dataset, 0, "", "dataset has no camera");
  if (sequence.imu.empty()) throw InputError(options.dataset, 0, "", "dataset has no IMU samples");
  const bool from_ground_truth = options.init == "ground-truth";
  if (from_ground_truth && sequence.ground_truth.empty()) {
    throw InputError(options.dataset, 0, "", "--init ground-truth needs ground truth, and the dataset has none");
  }

  std::unique_ptr<DegradedSequence> degraded;  // outlives `input`, whose loader refers to it
  RunnerInput input;
  if (degradation) {
    std::cout << "# effective degradation config\n" << toYaml(*degradation);
    degraded = std::make_unique<DegradedSequence>(sequence, *degradation);
    input = degraded->runnerInput(0);
  } else {
    input = cleanInput(sequence);
  }
  // Ground truth is on the IMU clock: t_imu = t_cam + td.
  const TimestampNs td = sequence.cameras.front().calibration.time_offset_ns;
  const std::vector<GroundTruthState>& gt = sequence.ground_truth;
  input.ground_truth_state = [&gt, td](TimestampNs t_cam) { return groundTruthStateAt(gt, t_cam + td); };

  EstimatorRequest request;
  request.name = options.estimator;
  request.frontend_config = options.frontend_config;
  request.model = options.model;
  request.estimator_config = options.estimator_config;
  EstimatorBundle bundle = makeEstimator(request, sequence);
  if (from_ground_truth) std::cout << "NOTE: initialized from ground truth (benchmarking mode)\n";
  ProgressPrinter progress("run " + options.estimator);
  RunnerOptions runner;
  runner.initialize_from_ground_truth = from_ground_truth;
  runner.progress = [&](std::size_t done, std::size_t total) { progress.update(done, total); };
  const RunResult result = runEstimator(*bundle.estimator, input, runner);

  writeTrajectory(result.trajectory, options.output, TrajectoryFormat::kTum);
  const nlohmann::json diagnostics = diagnosticsJson(options, sequence, degradation, result, bundle);
  if (!options.diagnostics.empty()) {
    writeFileAtomically(options.diagnostics, [&](std::ostream& out) { out << diagnostics.dump(2) << "\n"; });
  }
  if (!options.measurements.empty()) {
    if (!bundle.measurement_rows) {
      throw InputError(options.measurements, 0, "--measurements", options.estimator + " has no learned front end");
    }
    writeFileAtomically(options.measurements, [&](std::ostream& out) {
      for (const std::string& row : bundle.measurement_rows()) out << row << "\n";
    });
  }

  std::cout << options.estimator << ": " << result.diagnostics.frames << " frames ("
            << result.diagnostics.frames_missing << " missing), " << result.trajectory.size() << " poses, "
            << result.diagnostics.failures.size() << " failures, " << result.wall_time_s << " s ("
            << diagnostics["frames_per_second"].get<double>() << " frames/s)\n";
  for (const FailureEvent& f : result.diagnostics.failures) {
    std::cout << "  failure at " << formatNsAsSeconds(f.t_ns) << " s: " << f.reason << "\n";
  }
  if (!result.diagnostics.initialized_at_ns) {
    std::cerr << "ssf run: warning: the estimator never initialized; the trajectory is empty\n";
  }
  std::cout << "wrote " << options.output << (options.diagnostics.empty() ? "" : " and " + options.diagnostics)
            << "\n";
  return 0;
}

}  // namespace

Command registerRun(CLI::App& app) {
  auto options = std::make_shared<RunOptions>();
  CLI::App* sub = app.add_subcommand("run", "Run an estimator over a dataset and write its trajectory (TUM)");
  std::string names;
  for (const std::string& n : estimatorNames()) names += (names.empty() ? "" : ", ") + n;
  sub->add_option("--estimator,-e", options->estimator, "Estimator: " + names)
      ->required()
      ->check(CLI::IsMember(estimatorNames()));
  sub->add_option("dataset", options->dataset, "Dataset folder (EuRoC ASL or KITTI raw)")->required();
  sub->add_option("--out,-o", options->output, "Trajectory file to write (TUM)")->required();
  auto* preset = sub->add_option("--degrade", options->degrade_preset, "Degrade on the fly with a preset: none, vision, all")
                     ->check(CLI::IsMember({"none", "vision", "all"}));
  sub->add_option("--degrade-config", options->degrade_config, "Degrade on the fly with this YAML (config/degradations/)")
      ->check(CLI::ExistingFile)
      ->excludes(preset);
  sub->add_option("--seed", options->seed, "Seed of the degradations (overrides the config's)");
  sub->add_option("--init", options->init, "Initialization: static, ground-truth (benchmarking)")
      ->capture_default_str()
      ->check(CLI::IsMember({"static", "ground-truth"}));
  sub->add_option("--frontend-config", options->frontend_config, "Feature tracker YAML (config/frontends/klt.yaml)")
      ->check(CLI::ExistingFile);
  sub->add_option("--diagnostics", options->diagnostics, "Write diagnostics JSON here");
  sub->add_option("--model", options->model, "Learned model file (default: the shipped weights for the estimator)")
      ->check(CLI::ExistingFile);
  sub->add_option("--estimator-config", options->estimator_config, "Estimator YAML (config/estimators/)")
      ->check(CLI::ExistingFile);
  sub->add_option("--measurements", options->measurements,
                  "Write the learned front end's per-frame relative poses and masks (CSV)");
  return {sub, [options] { return runRun(*options); }};
}

}  // namespace ssf::cli
