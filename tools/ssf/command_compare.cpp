// `ssf compare [EXPERIMENT] --out DIR [--jobs N] [--fresh] [--no-plots] [--self-contained]
// [--shard K/N | --report-only]`: runs every estimator of an experiment on every dataset
// and condition (config/experiments/; the embedded default.yaml when no file is given) in
// parallel, and writes the paper-style report. The engine is ssf::experiment
// (experiment/); this file parses the options, calls it and prints. Layout of DIR:
//   report.md, report.html (figures linked; --self-contained embeds them), report.json,
//   tables/ (CSV and LaTeX), figures/, machine_dependent.md and machine/ (speed)
//   timings.json       wall times per run and phase (kept out of the report, which is
//                      identical when the experiment is rerun)
//   experiment.yaml    the experiment text that was run
//   datasets/          simulated sequences, rendered once per spec (experiment/datasets.h)
//   runs/<key>/        one folder per run (experiment/run_cell.h); reused when its inputs are unchanged
//   shards/            with --shard K/N: what each shard ran (experiment/shard_record.h); the
//                      report is then written by --report-only from the complete cache
// Failed runs do not stop the comparison: they are "Fail" cells with their reason.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "cli_values.h"
#include "commands.h"
#include "compare_console.h"
#include "compare_source.h"
#include "ssf/datasets/atomic_output.h"
#include "ssf/core/input_error.h"
#include "ssf/experiment/comparison_input.h"
#include "ssf/experiment/run_plan.h"
#include "ssf/experiment/run_key.h"
#include "ssf/experiment/shard_record.h"
#include "ssf/experiment/timings.h"
#include "ssf/report/comparison_report.h"
#include "ssf/report/writer.h"

namespace ssf::cli {
namespace {

namespace ex = ssf::experiment;
using Clock = std::chrono::steady_clock;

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

double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

/// A shard's share of the grid: run it, record what it ran, write no report.
int runShard(const CompareOptions& o, const ex::Shard& shard, const ex::Experiment& x,
             const std::vector<ex::PreparedDataset>& datasets, ex::RunPlan& plan, std::size_t jobs) {
  const auto start = Clock::now();
  printShardStart(shard, plan);
  executePendingPrinting(plan, x, datasets, jobs);
  const std::filesystem::path file = ex::shardRecordPath(o.out, shard);
  std::filesystem::create_directories(file.parent_path());
  const nlohmann::json record = ex::shardRecordJson(x, plan, shard, jobs, secondsSince(start));
  writeFileAtomically(file, [&](std::ostream& s) { s << record.dump(2) << "\n"; });
  const std::string report_only = "ssf compare " + (o.experiment.empty() ? std::string() : o.experiment + " ") +
                                  "--out " + o.out + " --report-only";
  printShardDone(shard, secondsSince(start), file, report_only);
  return 0;
}

/// Scores every run into `input` and writes the report with the speed section.
report::WrittenReport writeComparisonReport(const CompareOptions& o, const ex::Experiment& x,
                                            const std::vector<ex::PreparedDataset>& datasets, const ex::RunPlan& plan,
                                            std::size_t jobs, report::ComparisonInput& input) {
  std::vector<std::string> problems;
  input = ex::comparisonInput(x, datasets, plan, jobs, &problems);
  for (const std::string& problem : problems) std::cerr << "ssf compare: warning: " << problem << "\n";
  report::WriteOptions write_options;
  write_options.render_plots = !o.no_plots;
  write_options.self_contained = o.self_contained;
  report::Document document = report::buildComparisonReport(input);
  document.machine_dependent.push_back(report::speedSection(input, ex::runTimings(plan), jobs));
  const report::WrittenReport written = report::writeReport(document, o.out, write_options);
  for (const std::string& problem : written.plot_problems) std::cerr << "ssf compare: warning: " << problem << "\n";
  return written;
}

std::optional<ex::Shard> checkOptions(const CompareOptions& o) {
  if (o.out.empty()) throw InputError("command line", 0, "--out", "is required");
  if (o.report_only && (o.fresh || !o.shard.empty())) {
    throw InputError("command line", 0, "--report-only", "runs nothing: it cannot go with --fresh or --shard");
  }
  return o.shard.empty() ? std::nullopt : std::optional<ex::Shard>(ex::parseShard(o.shard));
}

int runCompare(const CompareOptions& o) {
  if (o.print_default) {
    std::cout << embeddedDefaultExperimentYaml();
    return 0;
  }
  const std::optional<ex::Shard> shard = checkOptions(o);
  const auto start = Clock::now();
  const ex::Experiment x = loadComparedExperiment(o.experiment);
  const std::size_t jobs = o.jobs > 0 ? o.jobs : std::max(1u, std::thread::hardware_concurrency());
  const std::filesystem::path out(o.out);
  requireCreatable(out / "report.html", "--out");
  std::filesystem::create_directories(out);
  printStart(x, jobs);
  ex::PhaseTimes phases;
  const auto datasets_start = Clock::now();
  const std::vector<ex::PreparedDataset> datasets = prepareDatasetsPrinting(x, out, jobs);
  phases.datasets_s = secondsSince(datasets_start);
  saveExperimentText(o.experiment, out);  // once the datasets are there: a failed start leaves no experiment.yaml

  const auto runs_start = Clock::now();
  ex::RunPlan plan = ex::planComparison(x, datasets, out / "runs", ex::buildIdentity(), o.fresh, shard);
  if (shard) return runShard(o, *shard, x, datasets, plan, jobs);
  if (o.report_only) ex::requireCompleteCache(x, plan);
  printPlan(plan);
  executePendingPrinting(plan, x, datasets, jobs);
  phases.runs_s = secondsSince(runs_start);

  const auto report_start = Clock::now();
  report::ComparisonInput input;
  const report::WrittenReport written = writeComparisonReport(o, x, datasets, plan, jobs, input);
  phases.report_s = secondsSince(report_start);
  const ex::RunCounts counts = ex::countRuns(plan, input.runs);
  phases.total_s = secondsSince(start);
  const nlohmann::json timings = ex::timingsJson(x, plan, counts, jobs, phases);
  writeFileAtomically(out / "timings.json", [&](std::ostream& s) { s << timings.dump(2) << "\n"; });
  printSummary(counts, secondsSince(start), written);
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
