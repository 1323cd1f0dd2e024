#pragma once
// The standard report of one or more evaluated estimates against the same ground truth
// (what `ssf evaluate --report` and the comparison tool write):
//  - summary table: ATE, the paper's MAE, KITTI t_rel/r_rel, RPE — one row per run;
//  - every metric's full statistics per run;
//  - per-degradation tables and bars (when labels were given);
//  - figures: top view of every aligned estimate over the ground truth, ATE over
//    travelled distance, per-frame error over distance, KITTI error per segment length,
//    per-degradation bars.
#include <string>
#include <vector>

#include "ssf/evaluation/evaluate.h"
#include "ssf/report/document.h"

namespace ssf::report {

struct EvaluatedRun {
  std::string name;  ///< shown in legends and tables
  evaluation::EvaluationResult result;
};

struct EvaluationReportOptions {
  std::string title = "Trajectory evaluation";
  std::vector<std::string> notes;  ///< paragraphs under the title (inputs, commands)
};

/// Top-view axes: the two axes along which the ground truth extends most (x/y for a
/// z-up world, x/z for KITTI's camera frame). Returns {first, second} in 0..2.
std::pair<int, int> topViewAxes(const std::vector<SE3>& ground_truth);

/// The runs share their ground truth (the first run's is drawn). Throws
/// std::invalid_argument for an empty list.
Document buildEvaluationReport(const std::vector<EvaluatedRun>& runs, const EvaluationReportOptions& options = {});

}  // namespace ssf::report
