// The report's input from a finished comparison (see comparison_input.h).
#include "ssf/experiment/comparison_input.h"

#include <cstdint>

#include "parallel.h"
#include "ssf/experiment/baselines.h"
#include "ssf/experiment/scoring.h"

namespace ssf::experiment {

namespace {

/// The paragraph on how the estimators start (one start: the same words as ever).
std::string startNote(const Experiment& experiment) {
  const std::vector<std::string>& starts = experiment.starts;
  if (starts.size() == 1 && starts.front() == kGroundTruthStart) {
    return "Benchmarking mode: every estimator starts from the ground-truth state at the first frame "
           "(initialization is not part of this comparison).";
  }
  if (starts.size() == 1) {
    return "Every estimator starts itself (initialization: " + starts.front() +
           "; dynamic starts: msckf, msckf-learned, optimizer-classical and optimizer-full; the others wait "
           "for rest).";
  }
  std::string list;
  for (const std::string& s : starts) list += (list.empty() ? "" : ", ") + s;
  const std::string example = experiment.estimators.empty() ? "msckf" : experiment.estimators.front().label;
  return "Every estimator runs once per start (initialization: " + list + "), one row per estimator and start, "
         "e.g. \"" + example + " (" + starts[1] + " start)\". The ground-truth start is the benchmarking "
         "shortcut (the ground-truth state at the first frame); the others are the estimator's own start (dynamic "
         "starts: msckf, msckf-learned, optimizer-classical and optimizer-full; the others wait for rest, and asked "
         "for a dynamic start they fail as never started). The Starts section says how and when each started.";
}

}  // namespace

std::size_t reportEstimator(const Experiment& experiment, const RunSpec& run) {
  return experiment.starts.size() > 1 ? run.estimator * experiment.starts.size() + run.start : run.estimator;
}

std::vector<std::string> reportNotes(const Experiment& experiment) {
  std::vector<std::string> notes;
  if (!experiment.description.empty()) notes.push_back(experiment.description);
  std::string seeds;
  for (std::uint64_t s : experiment.seeds) seeds += (seeds.empty() ? "" : ", ") + std::to_string(s);
  notes.push_back("Experiment: " + experiment.source + ". Degradation seeds: " + seeds +
                  " (clean runs do not depend on the seed and run once). Trajectory alignment for ATE: " +
                  experiment.alignment_name + ".");
  notes.push_back(startNote(experiment));
  notes.push_back("Wall times and speed are in timings.json and in the machine-dependent section at the end of "
                  "report.html (machine_dependent.md), so report.md, report.json and tables/ are identical when "
                  "the experiment is rerun.");
  return notes;
}

report::ComparisonInput comparisonInput(const Experiment& experiment, const std::vector<PreparedDataset>& datasets,
                                        const RunPlan& plan, std::size_t jobs, std::vector<std::string>* problems) {
  std::vector<Trajectory> ground_truth(datasets.size());
  for (std::size_t i = 0; i < datasets.size(); ++i) {
    if (datasets[i].sequence) ground_truth[i] = groundTruthTrajectory(*datasets[i].sequence);
  }
  report::ComparisonInput input;
  input.title = "Side-by-side comparison: " + experiment.name;
  input.notes = reportNotes(experiment);
  describeGrid(experiment, datasets, input);
  input.runs.resize(plan.runs.size());
  parallelFor(plan.runs.size(), jobs, [&](std::size_t i) {
    const RunSpec& run = plan.runs[i];
    const bool first_seed = run.seed == experiment.seeds.front();  // figures come from the first seed
    input.runs[i] = scoreRun(run, plan.records[i], experiment, datasets[run.dataset], ground_truth[run.dataset], first_seed);
    input.runs[i].estimator = reportEstimator(experiment, run);
  });
  input.baselines = computeBaselines(experiment, datasets, ground_truth, plan.runs, jobs, problems);
  return input;
}

}  // namespace ssf::experiment
