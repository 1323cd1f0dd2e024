// Robustness curves: error and Fail share against the intensity of a degradation sweep,
// per family (see comparison_parts.h) -- the paper's claim that learned fusion degrades
// gracefully while filters fail abruptly, measured.
#include <cstdio>

#include "axis_limits.h"
#include "comparison_parts.h"
#include "ssf/report/estimator_style.h"

namespace ssf::report::comparison {
namespace {

std::string intensityText(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g", value);
  return text;
}

double failShare(const CellRuns& cell) {
  return static_cast<double>(cell.runs.size() - cell.ok()) / static_cast<double>(cell.runs.size());
}

/// Datasets that ran sweep `sweep`, with its points by increasing intensity.
std::vector<std::pair<std::size_t, std::vector<std::size_t>>> sweepDatasets(const ComparisonInput& input,
                                                                          const Cells& cells,
                                                                          const std::string& sweep) {
  std::vector<std::pair<std::size_t, std::vector<std::size_t>>> out;
  for (std::size_t d = 0; d < input.datasets.size(); ++d) {
    std::vector<std::size_t> points = cells.sweepPointsOf(d, sweep);
    if (!points.empty()) out.emplace_back(d, std::move(points));
  }
  return out;
}

/// Error (top row) and Fail share (bottom row) panels of one family.
std::pair<LinePlot, LinePlot> familyPanels(const ComparisonInput& input, const Cells& cells, std::size_t d,
                                           const std::vector<std::size_t>& points, const std::string& family,
                                           const std::vector<LineStyle>& styles) {
  LinePlot error, fails;
  error.title = family + ": per-frame translation error";
  fails.title = family + ": share of runs that failed";
  error.x_label = fails.x_label = input.conditions[points.front()].intensity_label;
  error.y_label = "per-frame t error [m]";
  fails.y_label = "Fail share";
  fails.y_range = std::make_pair(-0.02, 1.02);
  for (std::size_t e = 0; e < input.estimators.size(); ++e) {
    if (input.estimators[e].family != family) continue;
    Series t, f;
    t.name = f.name = input.estimators[e].label;
    for (std::size_t c : points) {
      const CellRuns* cell = cells.find(d, c, e);
      if (cell == nullptr) continue;
      t.x.push_back(input.conditions[c].intensity);
      t.y.push_back(cell->mean(&ComparisonRun::t_mae_m));  // NaN (a gap) where every seed failed
      f.x.push_back(input.conditions[c].intensity);
      f.y.push_back(failShare(*cell));
    }
    if (t.x.empty()) continue;
    applyStyle(styles[e], t);
    applyStyle(styles[e], f);
    t.point_type = f.point_type = styles[e].point_type;
    error.series.push_back(std::move(t));
    fails.series.push_back(std::move(f));
  }
  return {error, fails};
}

Figure sweepFigure(const ComparisonInput& input, const Cells& cells, const std::string& sweep, std::size_t d,
                   const std::vector<std::size_t>& points) {
  const std::vector<LineStyle> styles = stylesOf(input);
  std::vector<LinePlot> errors, fails;
  std::vector<double> values;
  for (const std::string& family : familiesOf(input)) {
    auto [error, fail] = familyPanels(input, cells, d, points, family, styles);
    if (error.series.empty()) continue;
    for (const Series& s : error.series) values.insert(values.end(), s.y.begin(), s.y.end());
    errors.push_back(std::move(error));
    fails.push_back(std::move(fail));
  }
  const ErrorAxis axis = errorAxis(values, 0.95);
  PanelPlot plot;
  plot.title = "Robustness — " + sweep + " on " + input.datasets[d].name;
  plot.columns = errors.size();
  for (LinePlot& p : errors) {
    p.y_range = std::make_pair(0.0, axis.top);
    plot.panels.push_back(std::move(p));
  }
  for (LinePlot& p : fails) plot.panels.push_back(std::move(p));
  std::string caption = "Robustness curves on " + input.datasets[d].name + ": mean per-frame relative translation "
                        "error over the successful seeds (top; a gap where every seed failed) and the share of "
                        "failed runs (bottom) against the " + input.conditions[points.front()].intensity_label +
                        ", one column per family.";
  if (const std::string note = axis.note("m"); !note.empty()) caption += " " + note;
  return {safeId("sweep_" + sweep + "_" + input.datasets[d].name), caption, plot};
}

}  // namespace

std::vector<Table> sweepTables(const ComparisonInput& input, const Cells& cells) {
  std::vector<Table> tables;
  for (const std::string& sweep : sweepNames(input)) {
    for (const auto& [d, points] : sweepDatasets(input, cells, sweep)) {
      Table t;
      t.id = safeId("sweep_" + sweep + "_" + input.datasets[d].name);
      t.title = "Robustness — " + sweep + " on " + input.datasets[d].name + ": t [m] and Fail share by " +
                input.conditions[points.front()].intensity_label;
      t.columns = {"estimator", "family"};
      t.column_groups = {{"", 2}};
      for (std::size_t c : points) {
        t.columns.insert(t.columns.end(), {"t [m]", "Fail"});
        t.column_groups.push_back({intensityText(input.conditions[c].intensity), 2});
      }
      std::vector<std::string> families;
      for (std::size_t e = 0; e < input.estimators.size(); ++e) {
        std::vector<Cell> row = {input.estimators[e].label, input.estimators[e].family};
        for (std::size_t c : points) {
          const CellRuns* cell = cells.find(d, c, e);
          row.push_back(cell == nullptr ? Cell("–") : cell->ok() == 0 ? Cell("Fail")
                                                                       : Cell(cell->mean(&ComparisonRun::t_mae_m), 4));
          row.push_back(cell == nullptr ? Cell("–") : Cell(failShare(*cell), 2));
        }
        t.rows.push_back(std::move(row));
        families.push_back(input.estimators[e].family);
      }
      t.rule_before_rows = familyRules(families);
      t.note = "t: mean absolute per-frame relative translation error over the seeds that succeeded; Fail: the share "
               "of seeds that failed. Intensity 0 is the clean run.";
      tables.push_back(std::move(t));
    }
  }
  return tables;
}

std::vector<Figure> sweepFigures(const ComparisonInput& input, const Cells& cells) {
  std::vector<Figure> figures;
  for (const std::string& sweep : sweepNames(input)) {
    for (const auto& [d, points] : sweepDatasets(input, cells, sweep)) {
      figures.push_back(sweepFigure(input, cells, sweep, d, points));
    }
  }
  return figures;
}

}  // namespace ssf::report::comparison
