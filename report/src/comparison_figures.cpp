// Figures of the comparison report (see comparison_report.h).
#include <cctype>
#include <cmath>

#include "comparison_parts.h"

namespace ssf::report::comparison {
namespace {

// Okabe-Ito palette (colour-blind safe), as the evaluation report; ground truth is black.
const char* kPalette[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#F0E442"};
std::string color(std::size_t i) { return kPalette[i % (sizeof(kPalette) / sizeof(kPalette[0]))]; }
const char* kAxisNames[3] = {"x", "y", "z"};

std::string safeId(std::string text) {
  for (char& c : text) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') c = '_';
  }
  return text;
}

// Every dataset reader gives a z-up world (simulator, EuRoC, KITTI raw oxts), so the
// top view is x/y; picking the widest axes would turn a straight drive into a side view.
std::pair<int, int> axesOf(const std::vector<Eigen::Vector3d>&) { return {0, 1}; }

Series positions(const std::string& name, const std::vector<Eigen::Vector3d>& p, std::pair<int, int> axes,
                 const std::string& colour, Series::Style style) {
  Series s;
  s.name = name;
  s.color = colour;
  s.style = style;
  for (const Eigen::Vector3d& x : p) {
    s.x.push_back(x[axes.first]);
    s.y.push_back(x[axes.second]);
  }
  return s;
}

}  // namespace

std::vector<Figure> trajectoryFigures(const ComparisonInput& input, const Cells& cells) {
  std::vector<Figure> figures;
  for (std::size_t d = 0; d < input.datasets.size(); ++d) {
    for (std::size_t c : cells.conditionsOf(d)) {
      LinePlot plot;
      plot.equal_axes = true;
      std::pair<int, int> axes{0, 1};
      bool have_gt = false;
      std::vector<std::string> failed;
      for (std::size_t e = 0; e < input.estimators.size(); ++e) {
        const CellRuns* cell = cells.find(d, c, e);
        if (cell == nullptr) continue;
        const ComparisonRun* run = cell->firstOk();
        if (run == nullptr || !run->figures) {
          failed.push_back(input.estimators[e].label);
          continue;
        }
        if (!have_gt) {
          axes = axesOf(run->figures->p_W_gt);
          plot.series.push_back(positions("ground truth", run->figures->p_W_gt, axes, "black", Series::Style::kDashed));
          have_gt = true;
        }
        plot.series.push_back(
            positions(input.estimators[e].label, run->figures->p_W_est, axes, color(e), Series::Style::kLine));
      }
      if (!have_gt) continue;
      plot.title = input.datasets[d].name + " — " + input.conditions[c].name;
      plot.x_label = std::string(kAxisNames[axes.first]) + " [m]";
      plot.y_label = std::string(kAxisNames[axes.second]) + " [m]";
      std::string caption = "Fig. 3 — top view of the aligned trajectories on " + input.datasets[d].name + " under " +
                            input.conditions[c].name + " (first seed).";
      if (!failed.empty()) {
        caption += " Not drawn (Fail):";
        for (const std::string& f : failed) caption += " " + f;
        caption += ".";
      }
      figures.push_back({safeId("traj_" + input.datasets[d].name + "_" + input.conditions[c].name), caption, plot});
    }
  }
  return figures;
}

std::vector<Figure> errorOverDistanceFigures(const ComparisonInput& input, const Cells& cells) {
  std::vector<Figure> figures;
  for (std::size_t d = 0; d < input.datasets.size(); ++d) {
    const std::vector<std::size_t> conditions = cells.conditionsOf(d);
    if (conditions.empty()) continue;
    // The clean condition when there is one, else the first.
    std::size_t c = conditions.front();
    for (std::size_t k : conditions) {
      if (input.conditions[k].clean) {
        c = k;
        break;
      }
    }
    LinePlot plot;
    plot.title = "Per-frame translation error over distance — " + input.datasets[d].name + ", " + input.conditions[c].name;
    plot.x_label = "distance travelled [m]";
    plot.y_label = "per-frame translation error [m]";
    for (std::size_t e = 0; e < input.estimators.size(); ++e) {
      const CellRuns* cell = cells.find(d, c, e);
      const ComparisonRun* run = cell ? cell->firstOk() : nullptr;
      if (run == nullptr || !run->figures) continue;
      Series s;
      s.name = input.estimators[e].label;
      s.color = color(e);
      s.x = run->figures->pair_distance_m;
      s.y = run->figures->pair_translation_error;
      plot.series.push_back(std::move(s));
    }
    if (plot.series.empty()) continue;
    figures.push_back({safeId("error_distance_" + input.datasets[d].name),
                       "Per-frame relative translation error against distance travelled (first seed).", plot});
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
