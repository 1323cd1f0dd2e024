// Robust axis limits (see axis_limits.h).
#include "axis_limits.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace ssf::report::comparison {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string formatted(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.3g", value);
  return text;
}

struct Extent {
  double low = std::numeric_limits<double>::infinity();
  double high = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    low = std::min(low, v);
    high = std::max(high, v);
  }
  bool valid() const { return low <= high; }
};

AxisRange withMargin(const Extent& e, double margin_share) {
  if (!e.valid()) return std::nullopt;
  const double margin = std::max(margin_share * (e.high - e.low), 0.5);  // at least 0.5 m
  return std::make_pair(e.low - margin, e.high + margin);
}

bool outside(const Series& s, const AxisRange& x, const AxisRange& y) {
  for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
    if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
    if (s.x[i] < x->first || s.x[i] > x->second || s.y[i] < y->first || s.y[i] > y->second) return true;
  }
  return false;
}

}  // namespace

double quantile(std::vector<double> values, double q) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return std::isnan(v); }), values.end());
  if (values.empty()) return kNaN;
  std::sort(values.begin(), values.end());
  const double at = std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1);
  const std::size_t below = static_cast<std::size_t>(std::floor(at));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  return values[below] + (at - static_cast<double>(below)) * (values[above] - values[below]);
}

ErrorAxis errorAxis(const std::vector<double>& values, double q) {
  ErrorAxis axis;
  const double cut = quantile(values, q);
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    ++axis.total;
    axis.largest = std::max(axis.largest, v);
  }
  if (axis.total == 0 || !(axis.largest > 0.0)) return axis;
  if (axis.largest <= 1.5 * cut) {
    axis.top = 1.05 * axis.largest;
    return axis;
  }
  axis.top = 1.05 * cut;
  for (double v : values) axis.clipped += std::isfinite(v) && v > axis.top ? 1 : 0;
  return axis;
}

std::string ErrorAxis::note(const std::string& unit) const {
  if (clipped == 0) return "";
  return "The y axis is clipped at the 99th percentile of the plotted values (" + formatted(top) + " " + unit + "): " +
         std::to_string(clipped) + " of " + std::to_string(total) + " points lie above it, up to " + formatted(largest) +
         " " + unit + " (every value is in the figure's CSV).";
}

std::vector<std::string> fitTopView(std::vector<LinePlot>& panels) {
  Extent x, y;
  for (const LinePlot& panel : panels) {
    for (std::size_t s = 0; s < panel.series.size(); ++s) {
      const Series& series = panel.series[s];
      if (s + 1 == panel.series.size()) {  // the reference: all of it
        for (double v : series.x) x.add(v);
        for (double v : series.y) y.add(v);
        continue;
      }
      x.add(quantile(series.x, 0.02));
      x.add(quantile(series.x, 0.98));
      y.add(quantile(series.y, 0.02));
      y.add(quantile(series.y, 0.98));
    }
  }
  AxisRange x_range = withMargin(x, 0.05), y_range = withMargin(y, 0.05);
  std::vector<std::string> leaving;
  if (!x_range || !y_range) return leaving;
  // At one metre per metre a straight drive would be a sliver: the short side is widened
  // (about its centre) to at least half the long one.
  const double width = x_range->second - x_range->first, height = y_range->second - y_range->first;
  auto widen = [](AxisRange& r, double to) {
    const double centre = 0.5 * (r->first + r->second);
    r = std::make_pair(centre - 0.5 * to, centre + 0.5 * to);
  };
  if (height < 0.5 * width) widen(y_range, 0.5 * width);
  if (width < 0.5 * height) widen(x_range, 0.5 * height);
  for (LinePlot& panel : panels) {
    panel.x_range = x_range;
    panel.y_range = y_range;
    for (std::size_t s = 0; s + 1 < panel.series.size(); ++s) {
      if (outside(panel.series[s], x_range, y_range)) leaving.push_back(panel.series[s].name);
    }
  }
  return leaving;
}

}  // namespace ssf::report::comparison
