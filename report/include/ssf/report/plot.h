#pragma once
// Plot descriptions, independent of how they are drawn (gnuplot.h renders them).
#include <string>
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
};

/// Lines or points over a shared x axis; `equal_axes` keeps one metre the same length on
/// both axes (top views of trajectories).
struct LinePlot {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<Series> series;
  bool equal_axes = false;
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

using Plot = std::variant<LinePlot, BarChart>;

/// The plot's numbers as CSV (so every plotted number is also available as text):
/// line plots in long form "series,x,y"; bar charts "category,<group>,...".
std::string plotDataCsv(const Plot& plot);

}  // namespace ssf::report
