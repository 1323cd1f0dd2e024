// `ssf compare [EXPERIMENT] --out DIR [--jobs N] [--fresh] [--no-plots] [--self-contained]
// [--shard K/N | --report-only]`: runs every
// estimator of an experiment on every dataset and condition (config/experiments/;
// the embedded default.yaml when no file is given) in parallel, and writes the
// paper-style report. Layout of DIR:
//   report.md, report.html (figures linked; --self-contained embeds them), report.json,
//   tables/ (CSV and LaTeX), figures/, machine_dependent.md and machine/ (speed)
//   timings.json       wall times per run and phase (kept out of the report, which is
//                      identical when the experiment is rerun)
//   experiment.yaml    the experiment text that was run
//   datasets/          simulated sequences, rendered once per spec
//   runs/<key>/        one folder per run (compare_runs.h); reused when its inputs are unchanged
//   shards/            with --shard K/N: what each shard ran (compare_shard.h); the report is
//                      then written by --report-only from the complete cache
// Failed runs do not stop the comparison: they are "Fail" cells with their reason.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_values.h"
#include "commands.h"
#include "compare_baselines.h"
#include "compare_datasets.h"
#include "compare_experiment.h"
#include "compare_parallel.h"
#include "compare_runs.h"
#include "compare_scoring.h"
#include "compare_shard.h"
#include "ssf/pipeline/estimator_registry.h"
#include "progress.h"
#include "ssf/datasets/atomic_output.h"
#include "ssf/estimator/input_error.h"
#include "ssf/report/comparison_report.h"
#include "ssf/report/comparison_speed.h"
#include "ssf/report/writer.h"

namespace ssf::cli {
namespace {

struct CompareOptions {
  std::string experiment;  ///< YAML file; empty = the embedded default
  std::string out;         ///< output folder
  std::size_t jobs = 0;    ///< parallel runs; 0 = hardware concurrency
  bool fresh = false;      ///< ignore cached run results (datasets are still reused)
  bool no_plots = false;   ///< skip gnuplot
  bool self_contained = false;  ///< embed the PNGs in report.html
  std::string shard;            ///< "K/N": run only this shard's runs, write no report
  bool report_only = false;     ///< run nothing: the report from a complete cache
  bool print_default = false;
};

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string fixed(double value, int decimals) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.*f", decimals, value);
  return text;
}

/// Ground-truth path length over the camera frames' span (real-motion renders keep the
/// whole flight's ground truth, but only the rendered frames are evaluated).
double pathLength(const Sequence& sequence) {
  const auto& frames = sequence.cameras.front().frames;
  if (frames.empty()) return 0.0;
  const TimestampNs td = sequence.cameras.front().calibration.time_offset_ns;
  const TimestampNs first = frames.front().t_ns + td, last = frames.back().t_ns + td;
  double length = 0.0;
  for (std::size_t i = 1; i < sequence.ground_truth.size(); ++i) {
    const GroundTruthState& a = sequence.ground_truth[i - 1];
    const GroundTruthState& b = sequence.ground_truth[i];
    if (a.t_ns >= first && b.t_ns <= last) length += (b.T_W_B.translation() - a.T_W_B.translation()).norm();
  }
  return length;
}

std::string describe(const DatasetSpec& spec, const PreparedDataset& prepared) {
  std::string text = spec.kind == DatasetSpec::Kind::kSimulated
                         ? "simulated " + spec.profile + ", seed " + std::to_string(spec.seed) + ", " +
                               fixed(spec.duration_s, 1) + " s, " + std::to_string(spec.width) + "x" +
                               std::to_string(spec.height)
                         : spec.kind == DatasetSpec::Kind::kRealMotion
                             ? "rendered along the real motion " + spec.trajectory.filename().string() +
                                   (spec.max_frames ? " (first " + std::to_string(spec.max_frames) + " frames)" : "")
                             : "folder " + spec.path.string();
  if (prepared.sequence) {
    text += ", " + std::to_string(prepared.sequence->cameras.front().frames.size()) + " frames, " +
            fixed(pathLength(*prepared.sequence), 1) + " m path";
  }
  return text;
}

bool isSingleKind(const DegradationConfig& c) {
  int kinds = 0;
  for (double p : {c.occlusion.event.probability, c.blur_noise.event.probability, c.missing_image.event.probability,
                   c.imu_noise_bias.event.probability, c.missing_imu.event.probability,
                   c.spatial_misalignment.event.probability, c.temporal_misalignment.event.probability}) {
    kinds += p > 0.0 ? 1 : 0;
  }
  return kinds == 1;
}

std::string runLabel(const Experiment& x, const RunSpec& run) {
  return x.datasets[run.dataset].name + "/" + x.conditions[run.condition].name + "/" +
         x.estimators[run.estimator].label + (run.degradation ? " seed " + std::to_string(run.seed) : "");
}

Experiment loadFor(const CompareOptions& o) {
  return o.experiment.empty() ? parseExperiment(embeddedDefaultExperimentYaml(), "embedded default experiment",
                                                std::filesystem::current_path(), estimatorNames())
                              : loadExperiment(o.experiment, estimatorNames());
}

void saveExperimentText(const CompareOptions& o, const std::filesystem::path& out) {
  writeFileAtomically(out / "experiment.yaml", [&](std::ostream& s) {
    if (o.experiment.empty()) {
      s << embeddedDefaultExperimentYaml();
    } else {
      s << std::ifstream(o.experiment).rdbuf();
    }
  });
}

/// Renders what is not cached and reads every dataset once.
std::vector<PreparedDataset> prepareDatasets(const Experiment& experiment, const std::filesystem::path& out,
                                             std::size_t jobs) {
  for (const std::string& name : removeStaleRenders(out / "datasets")) {
    std::cout << "  removed " << name << " (left by a comparison that was killed)\n";
  }
  std::vector<PreparedDataset> datasets(experiment.datasets.size());
  std::mutex mutex;
  parallelFor(datasets.size(), jobs, [&](std::size_t i) {
    ProgressPrinter progress("render " + experiment.datasets[i].name);
    datasets[i] = prepareDataset(experiment.datasets[i], out / "datasets", [&](std::size_t done, std::size_t total) {
      std::lock_guard<std::mutex> lock(mutex);
      progress.update(done, total);
    });
    std::lock_guard<std::mutex> lock(mutex);
    const PreparedDataset& p = datasets[i];
    std::cout << "  dataset " << experiment.datasets[i].name << ": "
              << (p.sequence ? (p.generated ? "rendered " : "cached ") + p.folder.string() : "skipped, " + p.skipped_reason)
              << "\n";
  });
  return datasets;
}

/// The grid's runs, their records (cached ones filled in) and what is left to run.
struct Grid {
  std::vector<RunSpec> runs;
  std::vector<RunRecord> records;
  std::vector<std::size_t> pending;  ///< runs to execute here
  std::vector<std::size_t> missing;  ///< distinct runs neither cached nor run here (other shards)
  /// Cells with identical inputs (a sweep's rate 0 and the clean condition) share one run:
  /// (run, the earlier run it repeats).
  std::vector<std::pair<std::size_t, std::size_t>> shared;
};

Grid planGrid(const Experiment& experiment, const std::vector<PreparedDataset>& datasets,
              const std::filesystem::path& out, bool fresh, const std::optional<Shard>& shard) {
  Grid grid;
  grid.runs = planRuns(experiment, datasets, out / "runs", buildIdentity());
  grid.records.resize(grid.runs.size());
  std::map<std::string, std::size_t> first_of_key;
  for (std::size_t i = 0; i < grid.runs.size(); ++i) {
    const auto [it, inserted] = first_of_key.emplace(grid.runs[i].key, i);
    if (!inserted) {
      grid.shared.emplace_back(i, it->second);
      continue;
    }
    std::optional<RunRecord> cached = fresh ? std::nullopt : loadCachedRun(grid.runs[i]);
    if (cached) {
      grid.records[i] = std::move(*cached);
    } else if (!shard || inShard(first_of_key.size() - 1, *shard)) {
      grid.pending.push_back(i);
    } else {
      grid.missing.push_back(i);
    }
  }
  return grid;
}

/// Runs the pending runs in parallel with progress over frames, then fills the shared cells.
void executePending(Grid& grid, const Experiment& experiment, const std::vector<PreparedDataset>& datasets,
                    std::size_t jobs) {
  std::size_t total_frames = 0;
  for (std::size_t i : grid.pending) total_frames += grid.runs[i].frames;
  std::mutex mutex;
  std::size_t frames_done = 0, runs_done = 0;
  ProgressPrinter progress("compare (frames)");
  parallelFor(grid.pending.size(), jobs, [&](std::size_t k) {
    const RunSpec& run = grid.runs[grid.pending[k]];
    std::size_t reported = 0;
    RunRecord record = executeRun(run, experiment, datasets[run.dataset], [&](std::size_t done, std::size_t) {
      std::lock_guard<std::mutex> lock(mutex);
      frames_done += done - reported;
      reported = done;
      progress.update(frames_done, total_frames);
    });
    std::lock_guard<std::mutex> lock(mutex);
    frames_done += run.frames - std::min(reported, run.frames);
    ++runs_done;
    std::cout << "  [" << runs_done << "/" << grid.pending.size() << "] " << runLabel(experiment, run) << ": "
              << (record.ok ? "ok" : "Fail (" + record.reason + ")") << ", " << fixed(record.wall_time_s, 1) << " s\n";
    progress.update(frames_done, total_frames);
    grid.records[grid.pending[k]] = std::move(record);
  });
  for (const auto& [run, original] : grid.shared) grid.records[run] = grid.records[original];
}

/// Each distinct run's wall time and stage times, for the report's machine-dependent speed
/// table (a cell sharing an earlier run is timed once, as that run).
std::vector<report::RunTiming> runTimings(const Grid& grid) {
  std::vector<bool> repeats(grid.runs.size(), false);
  for (const auto& [run, original] : grid.shared) repeats[run] = true;
  std::vector<report::RunTiming> timings;
  for (std::size_t i = 0; i < grid.runs.size(); ++i) {
    if (repeats[i]) continue;
    const RunRecord& record = grid.records[i];
    report::RunTiming t{i, record.wall_time_s, grid.runs[i].frames, {}, record.cached};
    const nlohmann::json& d = record.diagnostics;
    if (d.is_object() && d.contains("timings_ms") && d["timings_ms"].is_object()) {
      for (const auto& [stage, ms] : d["timings_ms"].items()) {
        if (ms.is_number()) t.stage_ms[stage] = ms.get<double>();
      }
    }
    timings.push_back(std::move(t));
  }
  return timings;
}

std::vector<std::string> reportNotes(const Experiment& experiment) {
  std::vector<std::string> notes;
  if (!experiment.description.empty()) notes.push_back(experiment.description);
  std::string seeds;
  for (std::uint64_t s : experiment.seeds) seeds += (seeds.empty() ? "" : ", ") + std::to_string(s);
  notes.push_back("Experiment: " + experiment.source + ". Degradation seeds: " + seeds +
                  " (clean runs do not depend on the seed and run once). Trajectory alignment for ATE: " +
                  experiment.alignment_name + ".");
  if (experiment.initialize_from_ground_truth) {
    notes.push_back("Benchmarking mode: every estimator starts from the ground-truth state at the first frame "
                    "(initialization is not part of this comparison).");
  } else {
    notes.push_back("Every estimator starts itself (initialization: " + experiment.initialization +
                    "; dynamic starts: msckf, msckf-learned, optimizer-classical and optimizer-full; the others wait "
                    "for rest).");
  }
  notes.push_back("Wall times and speed are in timings.json and in the machine-dependent section at the end of "
                  "report.html (machine_dependent.md), so report.md, report.json and tables/ are identical when "
                  "the experiment is rerun.");
  return notes;
}

/// Datasets, conditions and estimators as the report names them.
void describeGrid(const Experiment& experiment, const std::vector<PreparedDataset>& datasets,
                  report::ComparisonInput& input) {
  for (std::size_t d = 0; d < experiment.datasets.size(); ++d) {
    input.datasets.push_back({experiment.datasets[d].name, experiment.datasets[d].profile,
                              describe(experiment.datasets[d], datasets[d])});
    if (!datasets[d].sequence) input.skipped_datasets.emplace_back(experiment.datasets[d].name, datasets[d].skipped_reason);
  }
  for (const ConditionSpec& c : experiment.conditions) {
    input.conditions.push_back({c.name, c.description, !c.degradation.has_value(),
                                c.degradation.has_value() && isSingleKind(*c.degradation), c.sweep, c.intensity,
                                c.intensity_label});
  }
  for (const EstimatorSpec& e : experiment.estimators) {
    input.estimators.push_back({e.label, report::estimatorFamily(e.request.name), e.request.name});
  }
  for (const SkippedEstimator& s : experiment.skipped_estimators) input.skipped_estimators.emplace_back(s.name, s.reason);
}

/// Scores every run from its trajectory file (cached and fresh runs agree to the digit).
report::ComparisonInput comparisonInput(const Experiment& experiment, const std::vector<PreparedDataset>& datasets,
                                        const Grid& grid, std::size_t jobs) {
  std::vector<Trajectory> ground_truth(datasets.size());
  for (std::size_t i = 0; i < datasets.size(); ++i) {
    if (datasets[i].sequence) ground_truth[i] = groundTruthTrajectory(*datasets[i].sequence);
  }
  report::ComparisonInput input;
  input.title = "Side-by-side comparison: " + experiment.name;
  input.notes = reportNotes(experiment);
  describeGrid(experiment, datasets, input);
  input.runs.resize(grid.runs.size());
  parallelFor(grid.runs.size(), jobs, [&](std::size_t i) {
    const RunSpec& run = grid.runs[i];
    const bool first_seed = run.seed == experiment.seeds.front();  // figures come from the first seed
    input.runs[i] = scoreRun(run, grid.records[i], experiment, datasets[run.dataset], ground_truth[run.dataset], first_seed);
  });
  std::vector<std::string> baseline_problems;
  input.baselines = computeBaselines(experiment, datasets, ground_truth, grid.runs, jobs, &baseline_problems);
  for (const std::string& problem : baseline_problems) std::cerr << "ssf compare: warning: " << problem << "\n";
  return input;
}

nlohmann::json runTimingsJson(const Experiment& experiment, const Grid& grid) {
  nlohmann::json runs = nlohmann::json::array();
  for (std::size_t i = 0; i < grid.runs.size(); ++i) {
    const nlohmann::json& d = grid.records[i].diagnostics;
    runs.push_back({{"run", runLabel(experiment, grid.runs[i])},
                    {"key", grid.runs[i].key},
                    {"cached", grid.records[i].cached},
                    {"wall_time_s", grid.records[i].wall_time_s},
                    {"frames", grid.runs[i].frames},
                    {"frames_per_second", d.is_object() ? d.value("frames_per_second", 0.0) : 0.0},
                    {"timings_ms", d.is_object() && d.contains("timings_ms") ? d["timings_ms"] : nlohmann::json()}});
  }
  return runs;
}

/// A shard's share of the grid: run it, record what it ran, write no report.
int runShard(const CompareOptions& o, const Shard& shard, const Experiment& experiment,
             const std::vector<PreparedDataset>& datasets, Grid& grid, std::size_t jobs) {
  const auto start = std::chrono::steady_clock::now();
  std::cout << "ssf compare: shard " << shard.index << "/" << shard.count << ": " << grid.pending.size()
            << " runs to run here, " << grid.missing.size() << " left to the other shards\n";
  executePending(grid, experiment, datasets, jobs);
  nlohmann::json ran = nlohmann::json::array();
  for (std::size_t i : grid.pending) ran.push_back({{"run", runLabel(experiment, grid.runs[i])}, {"key", grid.runs[i].key}});
  const std::filesystem::path file = std::filesystem::path(o.out) / "shards" /
                                     ("shard-" + std::to_string(shard.index) + "-of-" + std::to_string(shard.count) + ".json");
  std::filesystem::create_directories(file.parent_path());
  const nlohmann::json record = {{"shard", shard.index}, {"of", shard.count}, {"jobs", jobs},
                                 {"wall_time_s", secondsSince(start)}, {"ran", ran}};
  writeFileAtomically(file, [&](std::ostream& s) { s << record.dump(2) << "\n"; });
  std::cout << "ssf compare: shard " << shard.index << "/" << shard.count << " done in "
            << fixed(secondsSince(start), 1) << " s (" << file.string() << "); once every shard is done: ssf compare "
            << (o.experiment.empty() ? std::string() : o.experiment + " ") << "--out " << o.out << " --report-only\n";
  return 0;
}

/// Refuses --report-only while runs are missing from the cache, naming the first.
void requireCompleteCache(const Experiment& experiment, const Grid& grid) {
  if (grid.pending.empty()) return;
  throw InputError("command line", 0, "--report-only",
                   std::to_string(grid.pending.size()) + " of " + std::to_string(grid.runs.size() - grid.shared.size()) +
                       " runs are not in the cache (first: " + runLabel(experiment, grid.runs[grid.pending.front()]) +
                       "); run the missing shards, or compare without --report-only");
}

int runCompare(const CompareOptions& o) {
  if (o.print_default) {
    std::cout << embeddedDefaultExperimentYaml();
    return 0;
  }
  if (o.out.empty()) throw InputError("command line", 0, "--out", "is required");
  if (o.report_only && (o.fresh || !o.shard.empty())) {
    throw InputError("command line", 0, "--report-only", "runs nothing: it cannot go with --fresh or --shard");
  }
  const std::optional<Shard> shard = o.shard.empty() ? std::nullopt : std::optional<Shard>(parseShard(o.shard));
  const auto start = std::chrono::steady_clock::now();
  const Experiment experiment = loadFor(o);
  const std::size_t jobs = o.jobs > 0 ? o.jobs : std::max(1u, std::thread::hardware_concurrency());
  const std::filesystem::path out(o.out);
  requireCreatable(out / "report.html", "--out");
  std::filesystem::create_directories(out);
  std::cout << "ssf compare: experiment '" << experiment.name << "' (" << experiment.source << "), "
            << experiment.datasets.size() << " datasets, " << experiment.conditions.size() << " conditions, "
            << experiment.estimators.size() << " estimators, " << experiment.seeds.size() << " seeds, " << jobs
            << " jobs\n";
  for (const SkippedEstimator& s : experiment.skipped_estimators) {
    std::cout << "  skipping estimator " << s.name << ": " << s.reason << "\n";
  }

  const auto datasets_start = std::chrono::steady_clock::now();
  const std::vector<PreparedDataset> datasets = prepareDatasets(experiment, out, jobs);
  const double datasets_s = secondsSince(datasets_start);
  saveExperimentText(o, out);  // once the datasets are there: a failed start leaves no experiment.yaml

  const auto runs_start = std::chrono::steady_clock::now();
  Grid grid = planGrid(experiment, datasets, out, o.fresh, shard);
  if (shard) return runShard(o, *shard, experiment, datasets, grid, jobs);
  if (o.report_only) requireCompleteCache(experiment, grid);
  std::cout << "ssf compare: " << grid.runs.size() << " runs, " << grid.runs.size() - grid.pending.size()
            << " cached or shared, " << grid.pending.size() << " to run\n";
  executePending(grid, experiment, datasets, jobs);
  const double runs_s = secondsSince(runs_start);

  const auto report_start = std::chrono::steady_clock::now();
  const report::ComparisonInput input = comparisonInput(experiment, datasets, grid, jobs);
  report::WriteOptions write_options;
  write_options.render_plots = !o.no_plots;
  write_options.self_contained = o.self_contained;
  report::Document document = report::buildComparisonReport(input);
  document.machine_dependent.push_back(report::speedSection(input, runTimings(grid), jobs));
  const report::WrittenReport written = report::writeReport(document, out, write_options);
  for (const std::string& problem : written.plot_problems) std::cerr << "ssf compare: warning: " << problem << "\n";
  const double report_s = secondsSince(report_start);

  // Timings, separate from the report.
  std::size_t cached = 0, failed = 0;
  for (std::size_t i = 0; i < grid.runs.size(); ++i) {
    cached += grid.records[i].cached ? 1 : 0;
    failed += input.runs[i].ok ? 0 : 1;
  }
  nlohmann::json timings;
  timings["jobs"] = jobs;
  timings["wall_time_s"] = {{"total", secondsSince(start)}, {"datasets", datasets_s}, {"runs", runs_s}, {"report", report_s}};
  timings["runs"] = runTimingsJson(experiment, grid);
  timings["runs_total"] = grid.runs.size();
  timings["runs_cached"] = cached;
  timings["runs_shared"] = grid.shared.size();  // cells answered by another cell's identical run
  timings["runs_failed"] = failed;
  writeFileAtomically(out / "timings.json", [&](std::ostream& s) { s << timings.dump(2) << "\n"; });

  std::cout << "ssf compare: " << grid.runs.size() << " runs (" << cached << " cached, " << failed << " Fail) in "
            << fixed(secondsSince(start), 1) << " s\n"
            << "report: " << written.html.string() << " (" << written.figures.size() << " figures; also "
            << written.markdown.string() << ", " << written.json.string() << ")\n";
  return 0;
}

}  // namespace

Command registerCompare(CLI::App& app) {
  auto options = std::make_shared<CompareOptions>();
  CLI::App* sub = app.add_subcommand(
      "compare", "Run every estimator on every dataset and condition of an experiment; write the paper-style report");
  sub->add_option("experiment", options->experiment,
                  "Experiment YAML (config/experiments/); default: the embedded default.yaml")
      ->check(CLI::ExistingFile);
  sub->add_option("--out,-o", options->out, "Output folder (report, cache of datasets and runs)");
  sub->add_option("--jobs,-j", options->jobs, "Runs in parallel (default: the number of cores)")
      ->check(WholeNumber(0, 4096));
  sub->add_flag("--fresh", options->fresh, "Rerun every estimator even when a cached result matches");
  sub->add_flag("--no-plots", options->no_plots, "Do not render figures with gnuplot");
  sub->add_flag("--self-contained", options->self_contained,
                "Embed the figures in report.html (one file to send around) instead of linking figures/*.png");
  sub->add_option("--shard", options->shard,
                  "K/N: run only the K-th of N round-robin shares of the grid into the shared cache and write no "
                  "report (one job of a cluster's job array); then --report-only");
  sub->add_flag("--report-only", options->report_only,
                "Run nothing: write the report from a complete cache (after every --shard has finished)");
  sub->add_flag("--print-default", options->print_default, "Print the embedded default experiment and exit");
  return {sub, [options] { return runCompare(*options); }};
}

}  // namespace ssf::cli
