// The Starts section of the comparison report, for experiments that start every estimator
// in several ways (ComparisonInput::starts): per estimator, dataset and condition how and
// when each start started, and its ATE beside the others' (see comparison_parts.h).
#include <cmath>
#include <limits>

#include "comparison_parts.h"

namespace ssf::report::comparison {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kGroundTruth = "ground-truth";

/// The report row of estimator `base` started `start`; npos when there is none.
std::size_t rowOf(const ComparisonInput& input, const std::string& base, const std::string& start) {
  for (std::size_t e = 0; e < input.estimators.size(); ++e) {
    if (input.estimators[e].base_label == base && input.estimators[e].start == start) return e;
  }
  return static_cast<std::size_t>(-1);
}

/// The estimators' own labels in report order, each once.
std::vector<std::string> baseLabels(const ComparisonInput& input) {
  std::vector<std::string> labels;
  for (const ComparisonEstimator& e : input.estimators) {
    if (labels.empty() || labels.back() != e.base_label) labels.push_back(e.base_label);
  }
  return labels;
}

/// "dynamic", "static/dynamic" when seeds differ, "never" for a run that did not start.
std::string howStarted(const CellRuns& cell) {
  std::vector<std::string> seen;
  for (const ComparisonRun* r : cell.runs) {
    const std::string how = r->started.empty() ? "never" : r->started;
    bool repeat = false;
    for (const std::string& s : seen) repeat = repeat || s == how;
    if (!repeat) seen.push_back(how);
  }
  std::string text;
  for (const std::string& s : seen) text += (text.empty() ? "" : "/") + s;
  return text;
}

/// [s] after the first frame, mean over the runs that started; "–" when none did.
Cell startedAfter(const CellRuns& cell) {
  double sum = 0.0;
  std::size_t n = 0;
  for (const ComparisonRun* r : cell.runs) {
    if (!std::isfinite(r->started_after_s)) continue;
    sum += r->started_after_s;
    ++n;
  }
  return n == 0 ? Cell("–") : Cell(sum / static_cast<double>(n), 2);
}

/// ATE of `cell` over that of the ground-truth start's cell; "–" when either has none.
Cell ateRatio(const CellRuns* cell, const CellRuns* ground_truth) {
  const double ate = cell && cell->ok() ? cell->mean(&ComparisonRun::ate_rmse_m) : kNaN;
  const double reference = ground_truth && ground_truth->ok() ? ground_truth->mean(&ComparisonRun::ate_rmse_m) : kNaN;
  if (!std::isfinite(ate) || !(reference > 0.0)) return Cell("–");
  return Cell(ate / reference, 2);
}

bool hasGroundTruthStart(const ComparisonInput& input) {
  for (const std::string& s : input.starts) {
    if (s == kGroundTruth) return true;
  }
  return false;
}

/// One row: the estimator on one dataset and condition, a column group per start.
std::vector<Cell> startsRow(const ComparisonInput& input, const Cells& cells, const std::string& base, std::size_t d,
                            std::size_t c) {
  const bool ratios = hasGroundTruthStart(input);
  const CellRuns* ground_truth = ratios ? cells.find(d, c, rowOf(input, base, kGroundTruth)) : nullptr;
  std::vector<Cell> row = {base, input.datasets[d].name, input.conditions[c].name};
  for (const std::string& start : input.starts) {
    const CellRuns* cell = cells.find(d, c, rowOf(input, base, start));
    row.push_back(cell ? Cell(howStarted(*cell)) : Cell("–"));
    row.push_back(cell ? startedAfter(*cell) : Cell("–"));
    row.push_back(valueCell(cell, &ComparisonRun::ate_rmse_m, 4));
    if (ratios && start != kGroundTruth) row.push_back(ateRatio(cell, ground_truth));
  }
  return row;
}

}  // namespace

Table startsTable(const ComparisonInput& input, const Cells& cells) {
  const bool ratios = hasGroundTruthStart(input);
  Table t;
  t.id = "starts";
  t.title = "Starts — how and when each estimator started, and its ATE per start";
  t.columns = {"estimator", "dataset", "condition"};
  t.column_groups = {{"", 3}};
  for (const std::string& start : input.starts) {
    t.columns.insert(t.columns.end(), {"started", "after [s]", "ATE [m]"});
    const bool ratio = ratios && start != kGroundTruth;
    if (ratio) t.columns.push_back("ATE / gt start");
    t.column_groups.push_back({start + " start", ratio ? 4u : 3u});
  }
  std::vector<std::string> row_estimators;
  for (const std::string& base : baseLabels(input)) {
    for (std::size_t d = 0; d < input.datasets.size(); ++d) {
      for (std::size_t c : cells.conditionsOf(d)) {
        t.rows.push_back(startsRow(input, cells, base, d, c));
        row_estimators.push_back(base);
      }
    }
  }
  t.rule_before_rows = familyRules(row_estimators);
  t.note = "started: how the estimator reports its start (ground-truth: the benchmarking shortcut, the true state at "
           "the first frame; static: at rest; dynamic: while moving, from its tracks and the IMU; auto picks static "
           "at rest, else dynamic); never: it did not start (the reason is under Failures). after: seconds from the "
           "first camera frame to its first state, mean over seeds. ATE: RMSE after alignment, mean over the seeds "
           "that succeeded" +
           std::string(ratios ? "; ATE / gt start: that ATE over the ground-truth start's on the same dataset and "
                                "condition (above 1: the estimator's own start costs accuracy)."
                              : ".");
  return t;
}

}  // namespace ssf::report::comparison
