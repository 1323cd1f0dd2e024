#pragma once
// Scores one finished run against ground truth: reads the trajectory back from its
// file (so a fresh and a cached run give the very same numbers), evaluates it with
// the experiment's metrics, applies the failure criteria (lost frames, divergence)
// and, when the estimator wrote per-frame measurements, analyses its fusion masks.
#include "compare_datasets.h"
#include "compare_experiment.h"
#include "compare_runs.h"
#include "ssf/report/comparison.h"

namespace ssf::cli {

/// `keep_figures`: also fill ComparisonRun::figures (trajectories, error series, masks).
/// Never throws for a bad run: evaluation problems make it a failed run.
report::ComparisonRun scoreRun(const RunSpec& run, const RunRecord& record, const Experiment& experiment,
                               const PreparedDataset& dataset, const Trajectory& ground_truth, bool keep_figures);

}  // namespace ssf::cli
