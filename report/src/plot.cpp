#include "ssf/report/plot.h"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace ssf::report {
namespace {

std::string number(double v) {
  if (std::isnan(v)) return "";
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.17g", v);
  return buffer;
}

std::string quoted(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) out += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

std::string plotDataCsv(const Plot& plot) {
  std::ostringstream out;
  if (const auto* line = std::get_if<LinePlot>(&plot)) {
    out << "series," << quoted(line->x_label) << "," << quoted(line->y_label) << "\n";
    for (const auto& s : line->series) {
      for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
        out << quoted(s.name) << "," << number(s.x[i]) << "," << number(s.y[i]) << "\n";
      }
    }
    return out.str();
  }
  if (const auto* panels = std::get_if<PanelPlot>(&plot)) {
    out << "panel,series,x,y\n";
    for (const LinePlot& panel : panels->panels) {
      for (const auto& s : panel.series) {
        for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
          out << quoted(panel.title) << "," << quoted(s.name) << "," << number(s.x[i]) << "," << number(s.y[i]) << "\n";
        }
      }
    }
    return out.str();
  }
  const auto& bars = std::get<BarChart>(plot);
  out << "category";
  for (const auto& g : bars.groups) out << "," << quoted(g.name);
  out << "\n";
  for (std::size_t c = 0; c < bars.categories.size(); ++c) {
    out << quoted(bars.categories[c]);
    for (const auto& g : bars.groups) out << "," << (c < g.values.size() ? number(g.values[c]) : "");
    out << "\n";
  }
  return out.str();
}

}  // namespace ssf::report
