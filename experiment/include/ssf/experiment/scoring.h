#pragma once
// Scores one finished run against ground truth: reads the trajectory back from its
// file (so a fresh and a cached run give the very same numbers), evaluates it with
// the experiment's metrics, applies the Fail rules (fail_rules.h) and, when the
// estimator wrote per-frame measurements, analyses its fusion masks.
#include "ssf/experiment/datasets.h"
#include "ssf/experiment/experiment.h"
#include "ssf/experiment/grid.h"
#include "ssf/experiment/run_cell.h"
#include "ssf/report/comparison.h"

namespace ssf::experiment {

/// `keep_figures`: also fill ComparisonRun::figures (trajectories, error series, masks).
/// Never throws for a bad run: evaluation problems make it a failed run.
report::ComparisonRun scoreRun(const RunSpec& run, const RunRecord& record, const Experiment& experiment,
                               const PreparedDataset& dataset, const Trajectory& ground_truth, bool keep_figures);

}  // namespace ssf::experiment
