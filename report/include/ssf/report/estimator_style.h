#pragma once
// One fixed line style per estimator, the same in every figure of every report: a
// colour, a dash pattern per family (classical solid, learned dashed, hybrid dash-dot)
// and a marker, so lines stay apart in grey-scale print and for colour-blind readers.
// The twelve registered estimators have fixed styles; other labels (a second
// configuration of the same estimator, unknown names) take unused ones in order.
#include <string>
#include <vector>

#include "ssf/report/plot.h"

namespace ssf::report {

struct LineStyle {
  std::string color;   ///< "#rrggbb"
  int dash_type = 1;   ///< gnuplot dashtype (1 solid, 2 dashed, 4 dash-dot, ...)
  int point_type = 0;  ///< gnuplot point type of the markers
};

/// The reference (ground truth): bold black, drawn on top of the estimates.
LineStyle referenceStyle();

/// Styles for a report's estimators, in its order: `names[i]` is the registered name of
/// the i-th estimator (empty when unknown). Two estimators never share a style.
std::vector<LineStyle> estimatorStyles(const std::vector<std::string>& names);

/// `series` drawn in `style` (colour, dash, markers).
void applyStyle(const LineStyle& style, Series& series);

}  // namespace ssf::report
