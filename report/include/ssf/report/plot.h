#pragma once
// Plot descriptions, independent of how they are drawn (gnuplot.h renders them).
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace ssf::report {

struct Series {
  enum class Style { kLine, kPoints, kDashed };
  std::string name;
  std::vector<double> x;
  std::vector<double> y;
  Style style = Style::kLine;
  std::string color;  ///< "#rrggbb" or a gnuplot colour name; empty = automatic
  int dash_type = 0;       ///< gnuplot dashtype 1..5 (1 solid); 0 = as `style` says
  int point_type = 0;      ///< gnuplot point type of markers along a line; 0 = no markers
  double line_width = 0.0; ///< gnuplot lw; 0 = the default (2)
};

/// Fixed axis limits [low, high]; nullopt lets gnuplot fit the data.
using AxisRange = std::optional<std::pair<double, double>>;

/// Lines or points over a shared x axis; `equal_axes` keeps one metre the same length on
/// both axes (top views of trajectories).
struct LinePlot {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<Series> series;  ///< drawn in order: the last one is on top
  bool equal_axes = false;
  AxisRange x_range;
  AxisRange y_range;
  bool key = true;  ///< false: no legend (a panel whose neighbour carries it)
  /// Where the legend goes, always outside the data: kAuto is below a plot of its own and
  /// to the right of a panel (side by side, the room is beside it); tall top views in
  /// panels ask for kBelow.
  enum class KeyPlace { kAuto, kBelow, kRight };
  KeyPlace key_place = KeyPlace::kAuto;
};

/// Small multiples: line plots side by side on one canvas (e.g. one panel per estimator
/// family), `columns` panels per row, under one title. Panels carry their legend on
/// their right.
struct PanelPlot {
  std::string title;
  std::vector<LinePlot> panels;
  std::size_t columns = 3;
  int panel_height_px = 0;  ///< [px] per row; 0 = the renderer's default
};

/// Grouped bars: one cluster per category, one bar per group inside it.
struct BarChart {
  struct Group {
    std::string name;
    std::vector<double> values;  ///< one per category; NaN = no bar
    std::string color;           ///< "#rrggbb" or a gnuplot colour name; empty = automatic
  };
  std::string title;
  std::string y_label;
  std::vector<std::string> categories;
  std::vector<Group> groups;
};

using Plot = std::variant<LinePlot, BarChart, PanelPlot>;

/// The plot's numbers as CSV (so every plotted number is also available as text):
/// line plots in long form "series,x,y"; panel plots "panel,series,x,y"; bar charts
/// "category,<group>,...".
std::string plotDataCsv(const Plot& plot);

}  // namespace ssf::report
