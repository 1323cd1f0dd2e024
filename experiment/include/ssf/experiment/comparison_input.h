#pragma once
// The report's input (report/comparison.h) from a comparison whose runs are done: the
// grid as the report names it, every cell scored, the per-frame baselines, and the notes
// under the title. Plain data; report/ turns it into tables and figures.
#include <cstddef>
#include <string>
#include <vector>

#include "ssf/experiment/datasets.h"
#include "ssf/experiment/experiment.h"
#include "ssf/experiment/run_plan.h"
#include "ssf/report/comparison.h"

namespace ssf::experiment {

/// Scores every cell of `plan` from its trajectory file (cached and fresh runs agree to
/// the digit; figures from the first seed) on up to `jobs` threads, and computes the
/// baselines. A baseline that cannot be computed is left out and its problem appended to
/// `problems` (when given).
report::ComparisonInput comparisonInput(const Experiment& experiment, const std::vector<PreparedDataset>& datasets,
                                        const RunPlan& plan, std::size_t jobs,
                                        std::vector<std::string>* problems = nullptr);

/// The paragraphs under the report's title: description, seeds, alignment, initialization.
std::vector<std::string> reportNotes(const Experiment& experiment);

/// The report's estimator row of a cell: the estimator, or with several starts its row
/// for the cell's start (estimator-major: msckf's starts, then the next estimator's).
std::size_t reportEstimator(const Experiment& experiment, const RunSpec& run);

/// Datasets (with skipped ones), conditions and estimators (with skipped ones; one row
/// per estimator and start when the experiment has several starts) into `input`.
void describeGrid(const Experiment& experiment, const std::vector<PreparedDataset>& datasets,
                  report::ComparisonInput& input);

/// One line per dataset, e.g. "simulated car, seed 7, 8.0 s, 192x96, 81 frames, 40.1 m path"
/// (frames and path only when it was read).
std::string describeDataset(const DatasetSpec& spec, const PreparedDataset& prepared);

}  // namespace ssf::experiment
