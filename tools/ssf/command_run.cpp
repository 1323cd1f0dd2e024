// `ssf run --estimator NAME DATASET --out traj.txt
//   [--degrade PRESET | --degrade-config FILE] [--seed N] [--init static|ground-truth]
//   [--frontend-config FILE] [--diagnostics diag.json] [--states states.csv]`
// Runs one estimator over a dataset (optionally degraded on the fly, without copying
// images) and writes the body trajectory at every frame after initialization as TUM,
// plus a diagnostics JSON: timings, feature counts, failures with time and reason,
// and whether the run started from ground truth (a benchmarking shortcut, flagged in
// the JSON and on stdout). `--states` adds the state after each frame (velocity and
// biases too) in the ground-truth CSV layout. Every file is written atomically.
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "cli_values.h"
#include "commands.h"
#include "progress.h"
#include "ssf/datasets/atomic_output.h"
#include "ssf/datasets/dataset.h"
#include "ssf/datasets/euroc.h"
#include "ssf/datasets/trajectory.h"
#include "ssf/degradations/degradation_config.h"
#include "ssf/core/input_error.h"
#include "ssf/estimator/msckf_config.h"
#include "ssf/estimator/optimizer/sliding_window_config.h"
#include "ssf/experiment/run_pipeline.h"
#include "ssf/frontends/tracker_config.h"

namespace ssf::cli {
namespace {

using experiment::DiagnosticsSources;
using experiment::PipelineRequest;
using experiment::PipelineResult;

struct RunOptions {
  std::string estimator;                ///< msckf | imu-dead-reckoning
  std::string dataset;                  ///< EuRoC ASL or KITTI raw folder
  std::string output;                   ///< TUM trajectory file
  std::string degrade_preset;           ///< none | vision | all; empty = no degradation
  std::string degrade_config;           ///< degradation YAML; empty = none
  std::optional<std::uint64_t> seed;    ///< overrides the degradation config's seed
  std::string init = "auto";            ///< static | dynamic | auto | ground-truth
  bool init_given = false;              ///< --init on the command line (else an estimator YAML's `initialization` stands)
  std::string frontend_config;          ///< feature tracker YAML; empty = built-in defaults
  std::string diagnostics;              ///< diagnostics JSON; empty = not written
  std::string model;                    ///< learned model file; empty = shipped default
  std::string estimator_config;         ///< estimator YAML; empty = defaults
  std::string device = "cpu";           ///< where a learned network runs: cpu | cuda
  std::string measurements;             ///< per-frame learned measurements CSV; empty = not written
  std::string replay_measurements;      ///< hybrid-replay: recorded measurements CSV to feed
  std::string states;                   ///< per-frame state CSV (velocity, biases); empty = not written
  bool print_config = false;            ///< print the effective settings and exit
};

/// The estimator's state after each frame, in the ground-truth CSV layout.
std::vector<GroundTruthState> statesAsGroundTruthRows(const std::vector<ImuState>& states) {
  std::vector<GroundTruthState> rows;
  rows.reserve(states.size());
  for (const ImuState& s : states) {
    // An estimator may answer the same state twice (a frame that changed nothing); the
    // CSV keeps strictly increasing times, as the ground truth it mirrors.
    if (!rows.empty() && s.t_ns <= rows.back().t_ns) continue;
    rows.push_back({s.t_ns, s.pose(), s.v_W, s.gyro_bias, s.accel_bias});
  }
  return rows;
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

/// Every output is checked before the (long) run, not found unwritable after it.
void requireWritableOutputs(const RunOptions& options) {
  requireWritableFile(options.output, "--out");
  for (const auto& [path, option] : {std::pair{&options.diagnostics, "--diagnostics"}, {&options.states, "--states"},
                                     {&options.measurements, "--measurements"}}) {
    if (!path->empty()) requireWritableFile(*path, option);
  }
}

/// The tunable settings the run would use; the sensor values come from the dataset's
/// calibration and are not part of any of these files.
int printRunConfig(const RunOptions& options) {
  const std::string& estimator_config = options.estimator_config;
  const std::optional<InitializationMode> start = parseInitializationMode(options.init);
  const bool start_from_cli = start && (options.init_given || estimator_config.empty());
  std::cout << "# ssf run --estimator " << options.estimator << ": effective settings\n"
            << "# --- feature tracker (" << (options.frontend_config.empty() ? "built-in" : options.frontend_config)
            << "; msckf, msckf-learned, optimizer-*)\n"
            << toYaml(options.frontend_config.empty() ? FeatureTrackerOptions{}
                                                     : loadFeatureTrackerOptions(options.frontend_config));
  MsckfEstimatorOptions msckf;
  if (!estimator_config.empty()) applyMsckfConfig(estimator_config, msckf);
  if (start_from_cli) msckf.initialization = *start;
  optimizer::SlidingWindowOptions window =
      estimator_config.empty() ? optimizer::SlidingWindowOptions{} : optimizer::loadSlidingWindowOptions(estimator_config);
  if (start_from_cli) window.initialization = *start;
  std::cout << "# --- estimator (" << (estimator_config.empty() ? "built-in" : estimator_config)
            << "): msckf for msckf*, sliding_window for hybrid-* and optimizer-*\n"
            << msckfConfigYaml(msckf) << optimizer::toYaml(window);
  if (const std::optional<DegradationConfig> degradation = degradationConfig(options)) {
    std::cout << "# --- degradations\n" << toYaml(*degradation);
  }
  return 0;
}

int runRun(const RunOptions& options) {
  if (options.print_config) return printRunConfig(options);
  requireGiven(options.dataset, "dataset");
  requireGiven(options.output, "--out");
  if (!std::filesystem::exists(options.dataset)) {
    throw InputError(options.dataset, 0, "", "dataset folder does not exist");
  }
  requireWritableOutputs(options);
  const std::optional<DegradationConfig> degradation = degradationConfig(options);
  const Sequence sequence = readDataset(options.dataset);
  const bool from_ground_truth = options.init == "ground-truth";
  if (degradation) std::cout << "# effective degradation config\n" << toYaml(*degradation);

  PipelineRequest request;
  request.estimator.name = options.estimator;
  request.estimator.frontend_config = options.frontend_config;
  request.estimator.model = options.model;
  request.estimator.estimator_config = options.estimator_config;
  request.estimator.device = options.device;
  // --init wins; without it an estimator YAML's own `initialization` stands, else auto.
  if (!from_ground_truth && (options.init_given || options.estimator_config.empty())) {
    request.estimator.initialization = options.init;
  }
  request.estimator.replay_measurements = options.replay_measurements;
  request.estimator.log = &std::cout;
  request.measurements_output = options.measurements;
  request.degradation = degradation;
  request.initialize_from_ground_truth = from_ground_truth;
  if (from_ground_truth) std::cout << "NOTE: initialized from ground truth (benchmarking mode)\n";
  ProgressPrinter progress("run " + options.estimator);
  request.progress = [&](std::size_t done, std::size_t total) { progress.update(done, total); };
  const PipelineResult pipeline = experiment::runPipeline(sequence, request);
  const RunResult& result = pipeline.run;
  const BuiltEstimator& bundle = pipeline.bundle;

  DiagnosticsSources sources;
  sources.dataset = options.dataset;
  sources.degradation_source = options.degrade_config.empty() ? "preset " + options.degrade_preset : options.degrade_config;
  const nlohmann::json diagnostics = experiment::runDiagnosticsJson(request, sources, sequence, pipeline);
  if (!options.diagnostics.empty()) {
    writeFileAtomically(options.diagnostics, [&](std::ostream& out) { out << diagnostics.dump(2) << "\n"; });
  }
  if (!result.diagnostics.initialized_at_ns) {
    // An empty trajectory is no result: say why and write none.
    const bool from_cli = options.init_given || options.estimator_config.empty();
    std::cerr << "ssf run: error: " << options.estimator << " never started ("
              << (from_cli ? "--init " + options.init : "the initialization of " + options.estimator_config) << "): "
              << (result.diagnostics.not_started_reason.empty() ? "no start attempted"
                                                                 : result.diagnostics.not_started_reason)
              << (result.diagnostics.not_started_reason.rfind("static start", 0) == 0 &&
                          (options.init == "static" || !from_cli)
                      ? "; a platform that moves from the start needs --init auto or dynamic"
                      : "")
              << "\n";
    return 1;
  }
  writeTrajectory(result.trajectory, options.output, TrajectoryFormat::kTum);
  if (!options.states.empty()) writeStateCsv(statesAsGroundTruthRows(result.states), options.states);
  if (!options.measurements.empty()) {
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
  if (pipeline.frames_textureless > 0) {
    std::cerr << "ssf run: warning: " << pipeline.frames_textureless << " of " << result.diagnostics.frames
              << " frames have no usable texture (blank or constant images, e.g. all black): the camera saw "
                 "nothing there (frames_textureless in the diagnostics)\n";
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
  sub->add_option("dataset", options->dataset, "Dataset folder (EuRoC ASL or KITTI raw; required)");
  sub->add_option("--out,-o", options->output, "Trajectory file to write (TUM; required)");
  addPrintConfigFlag(sub, &options->print_config);
  auto* preset = sub->add_option("--degrade", options->degrade_preset, "Degrade on the fly with a preset: none, vision, all")
                     ->check(CLI::IsMember({"none", "vision", "all"}));
  sub->add_option("--degrade-config", options->degrade_config, "Degrade on the fly with this YAML (config/degradations/)")
      ->check(CLI::ExistingFile)
      ->excludes(preset);
  sub->add_option("--seed", options->seed, "Seed of the degradations (overrides the config's)")->check(WholeNumber());
  sub->add_option("--init", options->init,
                  "Start: static (wait for rest), dynamic (while moving, from the KLT tracks: msckf, msckf-learned, "
                  "optimizer-classical, optimizer-full), auto (static at rest, else dynamic where the estimator has "
                  "it), ground-truth (benchmarking); without it: an --estimator-config's `initialization`, else auto")
      ->capture_default_str()
      ->check(CLI::IsMember({"static", "dynamic", "auto", "ground-truth"}));
  sub->add_option("--frontend-config", options->frontend_config, "Feature tracker YAML (config/frontends/klt.yaml)")
      ->check(CLI::ExistingFile);
  sub->add_option("--diagnostics", options->diagnostics, "Write diagnostics JSON here");
  sub->add_option("--states", options->states,
                  "Write the state after each frame (position, attitude, velocity, biases) as an EuRoC ground-truth CSV "
                  "(neural-* and imu-dead-reckoning do not estimate biases: theirs stay at the start values)");
  sub->add_option("--model", options->model, "Learned model file (default: the shipped weights for the estimator)")
      ->check(CLI::ExistingFile);
  sub->add_option("--device", options->device,
                  "Where learned estimators run their network: cpu | cuda (a CUDA build of libtorch)")
      ->check(CLI::IsMember({"cpu", "cuda"}));
  sub->add_option("--estimator-config", options->estimator_config, "Estimator YAML (config/estimators/)")
      ->check(CLI::ExistingFile);
  sub->add_option("--measurements", options->measurements,
                  "Write the learned front end's per-frame relative poses and masks (CSV)");
  sub->add_option("--replay-measurements", options->replay_measurements,
                  "hybrid-replay: recorded learned measurements (CSV of --measurements) fed instead of a network")
      ->check(CLI::ExistingFile);
  CLI::Option* init = sub->get_option("--init");
  return {sub, [options, init] {
            options->init_given = init->count() > 0;
            return runRun(*options);
          }};
}

}  // namespace ssf::cli
