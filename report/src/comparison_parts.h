#pragma once
// Internal to the comparison report: runs grouped into cells (dataset, condition,
// estimator), and the builders of its tables and figures.
#include <cstddef>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "ssf/report/comparison.h"
#include "ssf/report/document.h"
#include "ssf/report/estimator_style.h"

namespace ssf::report::comparison {

/// The runs (one per seed) of one dataset x condition x estimator.
struct CellRuns {
  std::vector<const ComparisonRun*> runs;
  std::size_t ok() const;
  /// Mean of `field` over the successful runs (NaN when none or when any is NaN).
  double mean(double ComparisonRun::*field) const;
  /// The first successful run (figures are drawn from it), nullptr when none.
  const ComparisonRun* firstOk() const;
  /// Distinct failure reasons, joined with "; ".
  std::string reasons() const;
};

class Cells {
 public:
  explicit Cells(const ComparisonInput& input);
  /// nullptr when the grid has no such cell (condition not run on that dataset).
  const CellRuns* find(std::size_t dataset, std::size_t condition, std::size_t estimator) const;
  /// Conditions run on `dataset`, in experiment order, sweep points left out (they
  /// have their own figure and table).
  std::vector<std::size_t> conditionsOf(std::size_t dataset) const;
  /// The points of sweep `sweep` run on `dataset`, by increasing intensity.
  std::vector<std::size_t> sweepPointsOf(std::size_t dataset, const std::string& sweep) const;

 private:
  /// Conditions of `sweep` ("" = not a sweep point) run on `dataset`, by index.
  std::vector<std::size_t> conditionsOfSweep(std::size_t dataset, const std::string& sweep) const;

  const ComparisonInput* input_;
  std::map<std::tuple<std::size_t, std::size_t, std::size_t>, CellRuns> cells_;
};

/// A number cell, "Fail" when no seed succeeded, "(k/n Fail)" appended when some did not.
Cell valueCell(const CellRuns* cell, double ComparisonRun::*field, int precision);
/// "t / r" of the paper metric in one cell.
Cell paperCell(const CellRuns* cell);

/// Index of the condition named `name`, or npos.
std::size_t conditionIndex(const ComparisonInput& input, const std::string& name);

std::vector<Table> perKindTables(const ComparisonInput& input, const Cells& cells);       // Table 1
std::vector<Table> perProfileTables(const ComparisonInput& input, const Cells& cells);    // Tables 2-4
Table familyTable(const ComparisonInput& input, const Cells& cells);                      // Table 5
Table failuresTable(const ComparisonInput& input);
/// Runs that finished after re-initializing, with the estimator's reasons.
Table degradedTable(const ComparisonInput& input);
/// Inputs (dataset x condition x seed) with frames of no usable texture, and how many.
Table blankFramesTable(const ComparisonInput& input);
Table robustnessTable(const ComparisonInput& input, const Cells& cells, std::size_t condition);
std::vector<Table> perLabelTables(const ComparisonInput& input, const Cells& cells, std::size_t condition);

// The paper's per-frame relative pose error with baselines (comparison_frame_table.cpp): one table per
// dataset x condition, the lines checking that inertial variants beat vision-only on rotation and
// every variant beats IMU dead reckoning on translation, and the same numbers for report.json.
std::vector<Table> perFrameTables(const ComparisonInput& input, const Cells& cells);
std::vector<std::string> perFrameFindings(const ComparisonInput& input, const Cells& cells);
nlohmann::json perFrameData(const ComparisonInput& input, const Cells& cells);

/// `text` with every character but letters, digits, '_' and '-' replaced by '_' (file ids).
std::string safeId(std::string text);

/// The fixed line style of each of the input's estimators (estimator_style.h).
std::vector<LineStyle> stylesOf(const ComparisonInput& input);

/// Sweep names in experiment order.
std::vector<std::string> sweepNames(const ComparisonInput& input);

/// Families present, in report order (classical, learned, hybrid, other).
std::vector<std::string> familiesOf(const ComparisonInput& input);

/// Headline (comparison_headline.cpp): the best estimator of each family per dataset x
/// condition, and one sentence per dataset generated from the numbers.
Table headlineTable(const ComparisonInput& input, const Cells& cells);
std::vector<std::string> headlineSentences(const ComparisonInput& input, const Cells& cells);

/// Robustness curves (comparison_sweep.cpp): per sweep and dataset a table of error and
/// Fail share against intensity, and a figure with one panel per family.
std::vector<Table> sweepTables(const ComparisonInput& input, const Cells& cells);
std::vector<Figure> sweepFigures(const ComparisonInput& input, const Cells& cells);

/// Starts (comparison_starts.cpp), with several starts only: per estimator, dataset and
/// condition a column group per start (how it started, when, ATE, ATE over the ground-truth start's).
Table startsTable(const ComparisonInput& input, const Cells& cells);

/// Row indices where the family changes from the previous row (LaTeX rules).
std::vector<std::size_t> familyRules(const std::vector<std::string>& row_families);

std::vector<Figure> trajectoryFigures(const ComparisonInput& input, const Cells& cells);  // Fig. 3
std::vector<Figure> errorOverDistanceFigures(const ComparisonInput& input, const Cells& cells);
std::vector<Figure> selectionByLabelFigures(const ComparisonInput& input, const Cells& cells);  // Fig. 4
std::vector<Figure> selectionBySpeedFigures(const ComparisonInput& input, const Cells& cells);  // Fig. 5

}  // namespace ssf::report::comparison
