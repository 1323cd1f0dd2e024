#pragma once
// Axis limits that a few wild points do not set (internal to the comparison figures):
// a diverging estimate or one 2 m spike would otherwise squash every other line.
#include <cstddef>
#include <string>
#include <vector>

#include "ssf/report/plot.h"

namespace ssf::report::comparison {

/// The q-quantile (0..1) of `values` by linear interpolation; NaNs ignored; NaN when empty.
double quantile(std::vector<double> values, double q);

/// An error axis [0, top]: the largest value when it is within 1.5x the q-quantile,
/// else the q-quantile (clipped). `clipped` counts the values above the top.
struct ErrorAxis {
  double top = 1.0;
  std::size_t clipped = 0;
  std::size_t total = 0;
  double largest = 0.0;
  /// "" when nothing was clipped, else a sentence for the caption.
  std::string note(const std::string& unit) const;
};
ErrorAxis errorAxis(const std::vector<double>& values, double q = 0.99);

/// Top-view limits of `panels`: each panel's last series is the reference; the limits
/// hold the whole reference and the central 96 % of every estimate's coordinates, plus a
/// margin, the short side widened to half the long one. Returns the names of the series
/// that leave the frame.
std::vector<std::string> fitTopView(std::vector<LinePlot>& panels);

}  // namespace ssf::report::comparison
