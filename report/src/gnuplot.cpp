#include "ssf/report/gnuplot.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace ssf::report {
namespace {

namespace fs = std::filesystem;

bool isExecutableFile(const fs::path& path) {
  struct stat info {};
  return ::stat(path.c_str(), &info) == 0 && S_ISREG(info.st_mode) && ::access(path.c_str(), X_OK) == 0;
}

std::string findExecutable(const std::string& name) {
  if (name.find('/') != std::string::npos) return isExecutableFile(name) ? name : std::string{};
  const char* path_env = std::getenv("PATH");
  std::stringstream dirs(path_env != nullptr ? path_env : "");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const fs::path candidate = fs::path(dir) / name;
    if (isExecutableFile(candidate)) return candidate.string();
  }
  return {};
}

struct RunResult {
  int exit_status = -1;  ///< exit code, or -1 when it did not exit normally
  std::string output;    ///< stdout + stderr
};

/// Runs `executable script` (no shell), output captured through a log file.
RunResult runGnuplot(const std::string& executable, const fs::path& script, const fs::path& log) {
  RunResult result;
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("gnuplot: fork failed");
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, STDOUT_FILENO);
      ::dup2(fd, STDERR_FILENO);
      ::close(fd);
    }
    const std::string script_arg = script.string();
    std::vector<char*> argv = {const_cast<char*>(executable.c_str()), const_cast<char*>(script_arg.c_str()), nullptr};
    ::execv(executable.c_str(), argv.data());
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error("gnuplot: waitpid failed");
  }
  if (WIFEXITED(status)) result.exit_status = WEXITSTATUS(status);
  std::ifstream in(log);
  std::ostringstream text;
  text << in.rdbuf();
  result.output = text.str();
  return result;
}

/// A gnuplot double-quoted string.
std::string quote(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

/// A gnuplot single-quoted string (no escapes inside; '' is a quote).
std::string quotePath(const fs::path& path) {
  std::string out = "'";
  for (const char c : path.string()) {
    out += c;
    if (c == '\'') out += '\'';
  }
  return out + "'";
}

std::string number(double v) {
  if (!std::isfinite(v)) return "NaN";
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.10g", v);
  return buffer;
}

void writeText(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw std::runtime_error("gnuplot: cannot write " + path.string());
}

std::string seriesFile(std::size_t panel, std::size_t i) {
  return "series_" + std::to_string(panel) + "_" + std::to_string(i) + ".dat";
}

std::string range(const AxisRange& r) {
  return r ? "[" + number(r->first) + ":" + number(r->second) + "]" : std::string("[*:*]");
}

/// One series' plot clause: file, style, colour, title.
std::string seriesItem(const Series& s, const fs::path& data_file) {
  const int dash = s.dash_type > 0 ? s.dash_type : s.style == Series::Style::kDashed ? 2 : 1;
  const double width = s.line_width > 0.0 ? s.line_width : 2.0;
  std::string item = quotePath(data_file) + " using 1:2";
  if (s.style == Series::Style::kPoints) {
    item += " with points pt " + std::to_string(s.point_type > 0 ? s.point_type : 7) + " ps 0.6";
  } else if (s.point_type > 0) {
    // A marker every ~tenth point tells lines apart without colour vision.
    const std::size_t every = std::max<std::size_t>(1, s.x.size() / 10);
    item += " with linespoints lw " + number(width) + " dt " + std::to_string(dash) + " pt " +
            std::to_string(s.point_type) + " ps 1.1 pi " + std::to_string(every);
  } else {
    item += " with lines lw " + number(width) + " dt " + std::to_string(dash);
  }
  if (!s.color.empty()) item += " lc rgb " + quote(s.color);
  return item + " title " + quote(s.name);
}

/// Bottom margin [character heights] for a legend of `entries` below the x axis (at least
/// two entries a row) and `extra` lines of slanted tic labels.
int belowKeyMargin(std::size_t entries, int extra) { return 5 + extra + static_cast<int>((entries + 1) / 2); }

/// Settings and the plot command of one line plot (a whole figure or one panel); every
/// setting a previous panel may have changed is set again.
void writeLinePlot(std::ostream& gp, const LinePlot& line, const fs::path& work_dir, std::size_t panel,
                   bool in_panels) {
  const bool key_right = line.key_place == LinePlot::KeyPlace::kRight ||
                         (in_panels && line.key_place == LinePlot::KeyPlace::kAuto);
  gp << "set title " << quote(line.title) << "\n";
  gp << "set xlabel " << quote(line.x_label) << "\n";
  gp << "set ylabel " << quote(line.y_label) << "\n";
  if (!line.key) {
    gp << "unset key\n";
  } else if (key_right) {
    gp << "set key outside right top vertical box\n";
  } else {
    // A legend below needs room of its own, or gnuplot draws it over the x label.
    gp << "set key below horizontal box\nset bmargin " << belowKeyMargin(line.series.size(), 0) << "\n";
  }
  if (!line.key || key_right) gp << "set bmargin\n";
  gp << (line.equal_axes ? "set size ratio -1\n" : "set size noratio\n");
  gp << "set xrange " << range(line.x_range) << "\nset yrange " << range(line.y_range) << "\n";
  std::vector<std::string> items;
  for (std::size_t i = 0; i < line.series.size(); ++i) {
    if (!line.series[i].x.empty()) items.push_back(seriesItem(line.series[i], work_dir / seriesFile(panel, i)));
  }
  if (items.empty()) {
    gp << "set label 1 \"no data\" at graph 0.5,0.5 center\nplot [0:1][0:1] NaN notitle\nunset label 1\n";
    return;
  }
  gp << "plot ";
  for (std::size_t i = 0; i < items.size(); ++i) gp << (i ? ", \\\n     " : "") << items[i];
  gp << "\n";
}

void writeSeriesData(const LinePlot& line, const fs::path& work_dir, std::size_t panel) {
  for (std::size_t i = 0; i < line.series.size(); ++i) {
    const Series& s = line.series[i];
    std::ostringstream data;
    for (std::size_t k = 0; k < s.x.size() && k < s.y.size(); ++k) data << number(s.x[k]) << " " << number(s.y[k]) << "\n";
    writeText(work_dir / seriesFile(panel, i), data.str());
  }
}

}  // namespace

GnuplotRenderer::GnuplotRenderer(GnuplotOptions options) : options_(std::move(options)) {
  executable_path_ = findExecutable(options_.executable);
  if (executable_path_.empty()) {
    reason_ = "gnuplot not found ('" + options_.executable + "' in PATH); install gnuplot-nox to get plots";
    return;
  }
  static std::atomic<unsigned> probe_counter{0};
  const fs::path probe_dir = fs::temp_directory_path() / ("ssf_gnuplot_probe_" + std::to_string(::getpid()) + "_" +
                                                          std::to_string(probe_counter++));
  fs::create_directories(probe_dir);
  for (const std::string terminal : {"pngcairo", "png"}) {
    writeText(probe_dir / "probe.gp", "set terminal " + terminal + "\n");
    const RunResult run = runGnuplot(executable_path_, probe_dir / "probe.gp", probe_dir / "probe.log");
    if (run.exit_status == 0) {
      terminal_ = terminal;
      break;
    }
    reason_ = "gnuplot at " + executable_path_ + " has neither the pngcairo nor the png terminal: " + run.output;
  }
  if (!terminal_.empty()) reason_.clear();
  std::error_code ignored;
  fs::remove_all(probe_dir, ignored);
}

std::string GnuplotRenderer::script(const Plot& plot, const fs::path& png_path, const fs::path& work_dir) const {
  int width = options_.width_px, height = options_.height_px;
  const auto* panels = std::get_if<PanelPlot>(&plot);
  if (panels != nullptr) {
    const std::size_t columns = std::max<std::size_t>(1, std::min(panels->columns, panels->panels.size()));
    const std::size_t rows = (panels->panels.size() + columns - 1) / columns;
    width = static_cast<int>(columns) * options_.panel_width_px;
    const int row_height = panels->panel_height_px > 0 ? panels->panel_height_px : options_.panel_height_px;
    height = static_cast<int>(std::max<std::size_t>(1, rows)) * row_height;
  }
  std::ostringstream gp;
  gp << "set terminal " << (terminal_.empty() ? std::string("pngcairo") : terminal_) << " size " << width << ","
     << height << " font \"sans," << options_.font_size_pt << "\" noenhanced\n";
  gp << "set output " << quotePath(png_path) << "\n";
  gp << "set datafile missing \"NaN\"\n";
  gp << "set grid\n";
  if (const auto* line = std::get_if<LinePlot>(&plot)) {
    writeLinePlot(gp, *line, work_dir, 0, false);
    return gp.str();
  }
  if (panels != nullptr) {
    const std::size_t columns = std::max<std::size_t>(1, std::min(panels->columns, panels->panels.size()));
    const std::size_t rows = std::max<std::size_t>(1, (panels->panels.size() + columns - 1) / columns);
    gp << "set multiplot layout " << rows << "," << columns << " title " << quote(panels->title) << "\n";
    for (std::size_t p = 0; p < panels->panels.size(); ++p) writeLinePlot(gp, panels->panels[p], work_dir, p, true);
    gp << "unset multiplot\n";
    return gp.str();
  }
  const auto& bars = std::get<BarChart>(plot);
  gp << "set title " << quote(bars.title) << "\n";
  gp << "set ylabel " << quote(bars.y_label) << "\n";
  gp << "set style data histogram\nset style histogram cluster gap 1\n";
  gp << "set style fill solid 0.85 border -1\nset boxwidth 0.9\n";
  gp << "set yrange [0:*]\nset key below horizontal box\n";
  std::size_t longest = 0;
  for (const auto& c : bars.categories) longest = std::max(longest, c.size());
  // Long category names (degradation kinds) are slanted so neighbours do not overlap.
  gp << (longest > 8 ? "set xtics rotate by 25 right nomirror\n" : "set xtics nomirror\n");
  gp << "set bmargin " << belowKeyMargin(bars.groups.size(), longest > 8 ? 2 : 0) << "\n";
  if (bars.categories.empty() || bars.groups.empty()) {
    gp << "set label 1 \"no data\" at graph 0.5,0.5 center\nplot [0:1][0:1] NaN notitle\n";
    return gp.str();
  }
  gp << "plot ";
  for (std::size_t g = 0; g < bars.groups.size(); ++g) {
    gp << (g ? ", \\\n     " : "") << quotePath(work_dir / "bars.dat") << " using " << (g + 2)
       << (g == 0 ? ":xtic(1)" : "")
       << (bars.groups[g].color.empty() ? std::string() : " lc rgb " + quote(bars.groups[g].color)) << " title "
       << quote(bars.groups[g].name);
  }
  gp << "\n";
  return gp.str();
}

void GnuplotRenderer::render(const Plot& plot, const fs::path& png_path, const fs::path& work_dir) const {
  if (!available()) throw std::runtime_error(reason_);
  fs::create_directories(work_dir);
  if (const auto* line = std::get_if<LinePlot>(&plot)) {
    writeSeriesData(*line, work_dir, 0);
  } else if (const auto* panels = std::get_if<PanelPlot>(&plot)) {
    for (std::size_t p = 0; p < panels->panels.size(); ++p) writeSeriesData(panels->panels[p], work_dir, p);
  } else {
    const auto& bars = std::get<BarChart>(plot);
    std::ostringstream data;
    for (std::size_t c = 0; c < bars.categories.size(); ++c) {
      data << quote(bars.categories[c]);
      for (const auto& g : bars.groups) data << " " << (c < g.values.size() ? number(g.values[c]) : "NaN");
      data << "\n";
    }
    writeText(work_dir / "bars.dat", data.str());
  }
  const fs::path script_path = work_dir / "plot.gp";
  writeText(script_path, script(plot, png_path, work_dir));
  const RunResult run = runGnuplot(executable_path_, script_path, work_dir / "gnuplot.log");
  if (run.exit_status != 0) {
    throw std::runtime_error("gnuplot failed (exit status " + std::to_string(run.exit_status) + ") on " +
                             script_path.string() + ": " + run.output);
  }
  if (!fs::exists(png_path) || fs::file_size(png_path) == 0) {
    throw std::runtime_error("gnuplot wrote no image to " + png_path.string() + ": " + run.output);
  }
}

}  // namespace ssf::report
