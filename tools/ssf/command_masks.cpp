// `ssf masks --measurements m.csv --gt GT [--labels labels.csv] --out DIR`: interpretability
// of the fusion masks (paper Fig. 4 and Fig. 5). Reads the per-frame learned measurements
// (`ssf run --measurements`), the ground truth and optionally the degradation labels, and
// writes the visual / inertial selection rates per degradation label and binned against
// angular and linear speed as CSV, plus gnuplot PNGs when gnuplot is installed.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "ssf/core/time.h"
#include "commands.h"
#include "ssf/datasets/trajectory.h"
#include "ssf/degradations/labels.h"
#include "ssf/core/input_error.h"
#include "ssf/evaluation/mask_analysis.h"
#include "ssf/evaluation/relative_pose_csv.h"
#include "ssf/report/gnuplot.h"
#include "ssf/report/plot.h"

namespace ssf::cli {
namespace {

struct MasksOptions {
  std::string measurements;   ///< per-frame measurement CSV
  std::string gt;             ///< ground-truth trajectory file, or an ASL folder
  std::string labels;         ///< labels.csv from `ssf degrade` (optional)
  std::string out;            ///< output folder
  double time_offset_s = 0.0; ///< [s] td: ground truth (IMU clock) time = camera stamp + td
  int angular_bins = 10;
  int linear_bins = 10;
  double angular_bin_width = 0.0;  ///< [deg/s] 0 = from angular_bins
  double linear_bin_width = 0.0;   ///< [m/s] 0 = from linear_bins
};

/// A folder is read as EuRoC ASL (its ground-truth CSV); anything else as a trajectory file.
std::filesystem::path groundTruthFile(const std::string& gt) {
  if (!std::filesystem::is_directory(gt)) return gt;
  for (const char* relative : {"mav0/state_groundtruth_estimate0/data.csv", "state_groundtruth_estimate0/data.csv"}) {
    const std::filesystem::path candidate = std::filesystem::path(gt) / relative;
    if (std::filesystem::exists(candidate)) return candidate;
  }
  throw InputError(gt, 0, "--gt", "is a folder without mav0/state_groundtruth_estimate0/data.csv");
}

std::string rate(double v) {
  if (std::isnan(v)) return "   n/a";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%6.3f", v);
  return buffer;
}

report::LinePlot speedPlot(const std::vector<evaluation::SpeedBinSelection>& bins, const std::string& title,
                           const std::string& x_label) {
  report::LinePlot plot;
  plot.title = title;
  plot.x_label = x_label;
  plot.y_label = "selection rate";
  report::Series visual{"visual", {}, {}, report::Series::Style::kLine, "#1f77b4"};
  report::Series inertial{"inertial", {}, {}, report::Series::Style::kLine, "#d62728"};
  for (const auto& b : bins) {
    const double centre = 0.5 * (b.lower + b.upper);
    if (!std::isnan(b.rates.visual_mean)) {
      visual.x.push_back(centre);
      visual.y.push_back(b.rates.visual_mean);
    }
    if (!std::isnan(b.rates.inertial_mean)) {
      inertial.x.push_back(centre);
      inertial.y.push_back(b.rates.inertial_mean);
    }
  }
  for (auto* s : {&visual, &inertial}) {
    if (!s->x.empty()) plot.series.push_back(*s);
  }
  return plot;
}

int runMasks(const MasksOptions& o) {
  std::vector<RelativePoseMeasurement> measurements = evaluation::readRelativePoseCsv(o.measurements);
  if (measurements.empty()) throw InputError(o.measurements, 0, "", "has no measurement rows");
  const std::filesystem::path gt_path = groundTruthFile(o.gt);
  const Trajectory gt = readTrajectory(gt_path, detectTrajectoryFormat(gt_path));
  std::vector<FrameLabel> labels;
  if (!o.labels.empty()) labels = readLabelsCsv(o.labels);

  evaluation::MaskAnalysisOptions options;
  options.angular = {o.angular_bins, o.angular_bin_width};
  options.linear = {o.linear_bins, o.linear_bin_width};
  options.association.estimate_time_offset_ns = secondsToNs(o.time_offset_s);
  const evaluation::MaskAnalysis analysis = evaluation::analyzeMasks(std::move(measurements), labels, gt, options);

  const std::filesystem::path out(o.out);
  evaluation::writeMaskAnalysisCsv(analysis, out);
  std::cout << "measurements: " << o.measurements << " (" << analysis.measurements.size() << " pairs, "
            << analysis.pairs_without_ground_truth << " outside the ground truth)\n";
  std::cout << "selection rate per degradation label (pairs, visual, inertial):\n";
  for (const auto& g : analysis.by_label) {
    char line[160];
    std::snprintf(line, sizeof(line), "  %-22s %6zu  %s  %s\n", g.group.c_str(), g.rates.pairs,
                  rate(g.rates.visual_mean).c_str(), rate(g.rates.inertial_mean).c_str());
    std::cout << line;
  }

  report::BarChart bars;
  bars.title = "Selection rate per degradation";
  bars.y_label = "selection rate";
  report::BarChart::Group visual{"visual", {}, "#1f77b4"};
  report::BarChart::Group inertial{"inertial", {}, "#d62728"};
  for (const auto& g : analysis.by_label) {
    bars.categories.push_back(g.group);
    visual.values.push_back(g.rates.visual_mean);
    inertial.values.push_back(g.rates.inertial_mean);
  }
  bars.groups = {visual, inertial};
  const std::vector<std::pair<std::string, report::Plot>> plots = {
      {"selection_by_label", bars},
      {"selection_by_angular_speed",
       speedPlot(analysis.by_angular_speed, "Selection rate vs angular speed", "angular speed [deg/s]")},
      {"selection_by_linear_speed",
       speedPlot(analysis.by_linear_speed, "Selection rate vs linear speed", "linear speed [m/s]")},
  };
  const report::GnuplotRenderer gnuplot;
  if (!gnuplot.available()) {
    std::cerr << "ssf masks: warning: no plots (" << gnuplot.unavailableReason() << ")\n";
  } else {
    for (const auto& [name, plot] : plots) {
      if (const auto* line = std::get_if<report::LinePlot>(&plot); line != nullptr && line->series.empty()) continue;
      gnuplot.render(plot, out / (name + ".png"), out / "plot_data");
    }
  }
  std::cout << "wrote " << out.string() << " (selection_by_label, selection_by_angular_speed, "
            << "selection_by_linear_speed, pairs .csv" << (gnuplot.available() ? " and .png" : "") << ")\n";
  return 0;
}

}  // namespace

Command registerMasks(CLI::App& app) {
  auto options = std::make_shared<MasksOptions>();
  CLI::App* sub = app.add_subcommand(
      "masks", "Fusion-mask selection rates per degradation and against speed (paper Fig. 4, 5)");
  sub->add_option("--measurements", options->measurements, "Per-frame measurement CSV (ssf run --measurements)")
      ->required();
  sub->add_option("--gt", options->gt, "Ground truth: trajectory file (EuRoC CSV, TUM) or ASL folder")->required();
  sub->add_option("--labels", options->labels, "Degradation labels.csv (ssf degrade)");
  sub->add_option("--out", options->out, "Output folder (CSV and PNG)")->required();
  sub->add_option("--time-offset", options->time_offset_s, "td [s]: ground-truth time = camera stamp + td");
  sub->add_option("--angular-bins", options->angular_bins, "Equal angular-speed bins over [0, max]")
      ->check(CLI::Range(1, 1000));
  sub->add_option("--linear-bins", options->linear_bins, "Equal linear-speed bins over [0, max]")
      ->check(CLI::Range(1, 1000));
  sub->add_option("--angular-bin-width", options->angular_bin_width, "Fixed angular bin width [deg/s] (0: use bins)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--linear-bin-width", options->linear_bin_width, "Fixed linear bin width [m/s] (0: use bins)")
      ->check(CLI::NonNegativeNumber);
  return {sub, [options] { return runMasks(*options); }};
}

}  // namespace ssf::cli
