// Fixed estimator styles (see estimator_style.h).
#include "ssf/report/estimator_style.h"

#include <algorithm>
#include <map>

namespace ssf::report {
namespace {

// Colours from the Okabe-Ito and Paul Tol (muted) colour-blind-safe schemes; gnuplot
// point types 4/6/8/10/12 are open square, circle, triangle, inverted triangle, diamond.
const std::map<std::string, LineStyle>& registeredStyles() {
  static const std::map<std::string, LineStyle> styles = {
      {"msckf", {"#0072B2", 1, 4}},
      {"optimizer-classical", {"#D55E00", 1, 6}},
      {"imu-dead-reckoning", {"#777777", 1, 8}},
      {"neural-vo", {"#332288", 2, 4}},
      {"neural-direct", {"#88CCEE", 2, 6}},
      {"neural-soft", {"#117733", 2, 8}},
      {"neural-hard", {"#CC6677", 2, 12}},
      {"hybrid-direct", {"#44AA99", 4, 6}},
      {"hybrid-soft", {"#882255", 4, 8}},
      {"hybrid-hard", {"#E69F00", 4, 12}},
      {"msckf-learned", {"#AA4499", 4, 4}},
      {"optimizer-full", {"#999933", 4, 10}},
  };
  return styles;
}

// For labels beyond the registered twelve: colours x dash patterns x markers.
std::vector<LineStyle> spareStyles() {
  const char* colors[] = {"#56B4E9", "#DDCC77", "#009E73", "#CC79A7", "#661100", "#6699CC", "#0072B2", "#D55E00"};
  const int dashes[] = {3, 5, 1, 2};
  const int points[] = {1, 2, 3, 5, 7, 9, 11, 13};
  std::vector<LineStyle> out;
  for (int d = 0; d < 4; ++d) {
    for (int c = 0; c < 8; ++c) out.push_back({colors[c], dashes[d], points[(c + d) % 8]});
  }
  return out;
}

bool same(const LineStyle& a, const LineStyle& b) {
  return a.color == b.color && a.dash_type == b.dash_type && a.point_type == b.point_type;
}

}  // namespace

LineStyle referenceStyle() { return {"#000000", 1, 0}; }

std::vector<LineStyle> estimatorStyles(const std::vector<std::string>& names) {
  std::vector<LineStyle> out(names.size());
  std::vector<bool> assigned(names.size(), false);
  std::vector<LineStyle> taken;
  auto isTaken = [&taken](const LineStyle& s) {
    return std::any_of(taken.begin(), taken.end(), [&s](const LineStyle& t) { return same(s, t); });
  };
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto it = registeredStyles().find(names[i]);
    if (it == registeredStyles().end() || isTaken(it->second)) continue;
    out[i] = it->second;
    assigned[i] = true;
    taken.push_back(it->second);
  }
  // Spare styles never repeat a registered one, so a second hybrid-soft differs from the first.
  for (const auto& [name, style] : registeredStyles()) taken.push_back(style);
  const std::vector<LineStyle> spare = spareStyles();
  std::size_t next = 0;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (assigned[i]) continue;
    while (next < spare.size() && isTaken(spare[next])) ++next;
    out[i] = spare[next % spare.size()];
    taken.push_back(out[i]);
    ++next;
  }
  return out;
}

void applyStyle(const LineStyle& style, Series& series) {
  series.color = style.color;
  series.dash_type = style.dash_type;
  series.point_type = style.point_type;
  series.style = Series::Style::kLine;
}

}  // namespace ssf::report
