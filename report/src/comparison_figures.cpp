// Figures of the comparison report (see comparison_report.h).
#include <algorithm>
#include <cmath>
#include <optional>

#include "axis_limits.h"
#include "comparison_parts.h"
#include "ssf/report/estimator_style.h"

namespace ssf::report::comparison {
namespace {

const char* kAxisNames[3] = {"x", "y", "z"};

// Every dataset reader gives a z-up world (simulator, EuRoC, KITTI raw oxts), so the
// top view is x/y; picking the widest axes would turn a straight drive into a side view.
Series topView(const std::string& name, const std::vector<Eigen::Vector3d>& p) {
  Series s;
  s.name = name;
  for (const Eigen::Vector3d& x : p) {
    s.x.push_back(x[0]);
    s.y.push_back(x[1]);
  }
  return s;
}

Series reference(const std::vector<Eigen::Vector3d>& p_W_gt) {
  Series gt = topView("ground truth", p_W_gt);
  gt.color = referenceStyle().color;
  gt.line_width = 3.5;
  return gt;
}

/// A figure from per-family panels: one panel alone is a plain line plot.
Plot panelsOrPlot(std::string title, std::vector<LinePlot> panels, int panel_height_px = 0) {
  if (panels.size() == 1) {
    panels.front().title = title + " — " + panels.front().title;
    return panels.front();
  }
  PanelPlot plot;
  plot.title = std::move(title);
  plot.columns = panels.size();
  plot.panels = std::move(panels);
  plot.panel_height_px = panel_height_px;
  return plot;
}

/// " a, b, c" without repeats (an estimator leaves the frame in one panel only, but say it once).
std::string joined(const std::vector<std::string>& names) {
  std::vector<std::string> seen;
  std::string out;
  for (const std::string& n : names) {
    if (std::find(seen.begin(), seen.end(), n) != seen.end()) continue;
    seen.push_back(n);
    out += (out.empty() ? " " : ", ") + n;
  }
  return out;
}

/// The top views of one dataset x condition, one panel per family, the ground truth on top.
std::optional<Figure> trajectoryFigure(const ComparisonInput& input, const Cells& cells, std::size_t d, std::size_t c,
                                       const std::vector<LineStyle>& styles) {
  std::vector<LinePlot> panels;
  const std::vector<Eigen::Vector3d>* p_W_gt = nullptr;
  std::vector<std::string> failed;
  for (const std::string& family : familiesOf(input)) {
    LinePlot panel;
    panel.title = family;
    panel.equal_axes = true;
    panel.key_place = LinePlot::KeyPlace::kBelow;  // a top view is often tall: its legend goes under it
    panel.x_label = std::string(kAxisNames[0]) + " [m]";
    panel.y_label = std::string(kAxisNames[1]) + " [m]";
    for (std::size_t e = 0; e < input.estimators.size(); ++e) {
      const CellRuns* cell = input.estimators[e].family == family ? cells.find(d, c, e) : nullptr;
      if (cell == nullptr) continue;
      const ComparisonRun* run = cell->firstOk();
      if (run == nullptr || !run->figures) {
        failed.push_back(input.estimators[e].label);
        continue;
      }
      p_W_gt = &run->figures->p_W_gt;
      Series s = topView(input.estimators[e].label, run->figures->p_W_est);
      applyStyle(styles[e], s);
      panel.series.push_back(std::move(s));
    }
    if (!panel.series.empty()) panels.push_back(std::move(panel));
  }
  if (p_W_gt == nullptr) return std::nullopt;
  for (LinePlot& panel : panels) panel.series.push_back(reference(*p_W_gt));  // last: drawn on top
  const std::vector<std::string> leaving = fitTopView(panels);
  std::string caption = "Fig. 3 — top view of the aligned trajectories on " + input.datasets[d].name + " under " +
                        input.conditions[c].name + " (first seed), one panel per family, the ground truth in bold "
                        "black on top. Axes hold the whole ground truth and the central 96 % of each estimate.";
  if (!leaving.empty()) caption += " Partly outside the frame:" + joined(leaving) + ".";
  if (!failed.empty()) caption += " Not drawn (Fail):" + joined(failed) + ".";
  return Figure{safeId("traj_" + input.datasets[d].name + "_" + input.conditions[c].name), caption,
                panelsOrPlot(input.datasets[d].name + " — " + input.conditions[c].name, std::move(panels), 720)};
}

/// The clean condition of `dataset` when there is one, else its first.
std::size_t cleanOrFirst(const ComparisonInput& input, const std::vector<std::size_t>& conditions) {
  for (std::size_t k : conditions) {
    if (input.conditions[k].clean) return k;
  }
  return conditions.front();
}

}  // namespace

std::vector<LineStyle> stylesOf(const ComparisonInput& input) {
  std::vector<std::string> names;
  for (const ComparisonEstimator& e : input.estimators) names.push_back(e.name.empty() ? e.label : e.name);
  return estimatorStyles(names);
}

std::vector<Figure> trajectoryFigures(const ComparisonInput& input, const Cells& cells) {
  const std::vector<LineStyle> styles = stylesOf(input);
  std::vector<Figure> figures;
  for (std::size_t d = 0; d < input.datasets.size(); ++d) {
    for (std::size_t c : cells.conditionsOf(d)) {
      if (std::optional<Figure> f = trajectoryFigure(input, cells, d, c, styles)) figures.push_back(std::move(*f));
    }
  }
  return figures;
}

std::vector<Figure> errorOverDistanceFigures(const ComparisonInput& input, const Cells& cells) {
  const std::vector<LineStyle> styles = stylesOf(input);
  std::vector<Figure> figures;
  for (std::size_t d = 0; d < input.datasets.size(); ++d) {
    const std::vector<std::size_t> conditions = cells.conditionsOf(d);
    if (conditions.empty()) continue;
    const std::size_t c = cleanOrFirst(input, conditions);
    std::vector<LinePlot> panels;
    std::vector<double> all_errors;
    for (const std::string& family : familiesOf(input)) {
      LinePlot panel;
      panel.title = family;
      panel.x_label = "distance travelled [m]";
      panel.y_label = "per-frame translation error [m]";
      for (std::size_t e = 0; e < input.estimators.size(); ++e) {
        const CellRuns* cell = input.estimators[e].family == family ? cells.find(d, c, e) : nullptr;
        const ComparisonRun* run = cell ? cell->firstOk() : nullptr;
        if (run == nullptr || !run->figures) continue;
        Series s;
        s.name = input.estimators[e].label;
        s.x = run->figures->pair_distance_m;
        s.y = run->figures->pair_translation_error;
        applyStyle(styles[e], s);
        s.line_width = 1.5;
        all_errors.insert(all_errors.end(), s.y.begin(), s.y.end());
        panel.series.push_back(std::move(s));
      }
      if (!panel.series.empty()) panels.push_back(std::move(panel));
    }
    if (panels.empty()) continue;
    const ErrorAxis axis = errorAxis(all_errors);
    for (LinePlot& panel : panels) panel.y_range = std::make_pair(0.0, axis.top);
    std::string caption = "Per-frame relative translation error against distance travelled on " +
                          input.datasets[d].name + " under " + input.conditions[c].name +
                          " (first seed), one panel per family, the same y axis in each.";
    if (const std::string note = axis.note("m"); !note.empty()) caption += " " + note;
    figures.push_back({safeId("error_distance_" + input.datasets[d].name), caption,
                       panelsOrPlot("Per-frame translation error over distance — " + input.datasets[d].name + ", " +
                                        input.conditions[c].name,
                                    std::move(panels))});
  }
  return figures;
}

std::vector<Figure> selectionByLabelFigures(const ComparisonInput& input, const Cells& cells) {
  std::vector<Figure> figures;
  for (std::size_t d = 0; d < input.datasets.size(); ++d) {
    for (std::size_t c : cells.conditionsOf(d)) {
      if (input.conditions[c].clean) continue;
      for (std::size_t e = 0; e < input.estimators.size(); ++e) {
        const CellRuns* cell = cells.find(d, c, e);
        const ComparisonRun* run = cell ? cell->firstOk() : nullptr;
        if (run == nullptr || !run->figures || !run->figures->masks) continue;
        const evaluation::MaskAnalysis& m = *run->figures->masks;
        BarChart chart;
        chart.title = "Selection rates — " + input.estimators[e].label + ", " + input.datasets[d].name + ", " +
                      input.conditions[c].name;
        chart.y_label = "fraction of the feature kept";
        BarChart::Group visual{"visual", {}, "#0072B2"};
        BarChart::Group inertial{"inertial", {}, "#D55E00"};
        for (const evaluation::LabelSelection& l : m.by_label) {
          chart.categories.push_back(l.group);
          visual.values.push_back(l.rates.visual_mean);
          inertial.values.push_back(l.rates.inertial_mean);
        }
        chart.groups = {visual, inertial};
        figures.push_back({safeId("selection_" + input.datasets[d].name + "_" + input.conditions[c].name + "_" +
                                  input.estimators[e].label),
                           "Fig. 4 — visual and inertial selection rates per degradation (first seed).", chart});
      }
    }
  }
  return figures;
}

std::vector<Figure> selectionBySpeedFigures(const ComparisonInput& input, const Cells& cells) {
  std::vector<Figure> figures;
  for (std::size_t d = 0; d < input.datasets.size(); ++d) {
    for (std::size_t c : cells.conditionsOf(d)) {
      if (!input.conditions[c].clean) continue;
      for (std::size_t e = 0; e < input.estimators.size(); ++e) {
        const CellRuns* cell = cells.find(d, c, e);
        const ComparisonRun* run = cell ? cell->firstOk() : nullptr;
        if (run == nullptr || !run->figures || !run->figures->masks) continue;
        const evaluation::MaskAnalysis& m = *run->figures->masks;
        for (int which = 0; which < 2; ++which) {
          const auto& bins = which == 0 ? m.by_angular_speed : m.by_linear_speed;
          LinePlot plot;
          plot.title = "Selection vs " + std::string(which == 0 ? "angular" : "linear") + " speed — " +
                       input.estimators[e].label + ", " + input.datasets[d].name;
          plot.x_label = which == 0 ? "angular speed [deg/s]" : "linear speed [m/s]";
          plot.y_label = "fraction of the feature kept";
          Series visual{"visual", {}, {}, Series::Style::kLine, "#0072B2"};
          Series inertial{"inertial", {}, {}, Series::Style::kLine, "#D55E00"};
          for (const evaluation::SpeedBinSelection& b : bins) {
            if (b.rates.pairs == 0) continue;
            const double centre = 0.5 * (b.lower + b.upper);
            if (std::isfinite(b.rates.visual_mean)) {
              visual.x.push_back(centre);
              visual.y.push_back(b.rates.visual_mean);
            }
            if (std::isfinite(b.rates.inertial_mean)) {
              inertial.x.push_back(centre);
              inertial.y.push_back(b.rates.inertial_mean);
            }
          }
          if (!visual.x.empty()) plot.series.push_back(visual);
          if (!inertial.x.empty()) plot.series.push_back(inertial);
          if (plot.series.empty()) continue;
          figures.push_back({safeId(std::string(which == 0 ? "masks_angular_" : "masks_linear_") +
                                    input.datasets[d].name + "_" + input.estimators[e].label),
                             "Fig. 5 — selection rates against the true " +
                                 std::string(which == 0 ? "angular" : "linear") + " speed of the frame pair.",
                             plot});
        }
      }
    }
  }
  return figures;
}

}  // namespace ssf::report::comparison
