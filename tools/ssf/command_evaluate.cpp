// `ssf evaluate --gt FILE --est FILE`: associate, align and score an estimated
// trajectory against ground truth (ATE, the paper's per-frame MAE, KITTI t_rel/r_rel,
// RPE), split per degradation label with --labels; prints a table, writes JSON with
// --json and a Markdown/HTML report with plots with --report.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli_values.h"
#include "ssf/core/time.h"
#include "commands.h"
#include "ssf/datasets/atomic_output.h"
#include "ssf/datasets/trajectory.h"
#include "ssf/degradations/labels.h"
#include "ssf/core/input_error.h"
#include "ssf/evaluation/evaluate.h"
#include "ssf/evaluation/evaluation_json.h"
#include "ssf/report/evaluation_report.h"
#include "ssf/report/writer.h"

namespace ssf::cli {
namespace {

struct EvaluateCliOptions {
  std::string gt;                  ///< ground-truth trajectory file
  std::string est;                 ///< estimated trajectory file
  std::string format = "auto";     ///< both files: auto | tum | kitti | euroc
  std::string gt_format;           ///< overrides --format for the ground truth
  std::string est_format;          ///< overrides --format for the estimate
  std::string gt_times;            ///< KITTI times file of the ground truth (seconds per line)
  std::string est_times;           ///< KITTI times file of the estimate
  std::string align = "se3";       ///< none | se3 | sim3 | posyaw
  std::size_t align_first = 0;     ///< [poses] align on the first N pairs; 0 = all
  std::string labels;              ///< degradation labels CSV
  std::string json;                ///< JSON output file
  std::string report;              ///< report folder
  std::string name = "estimate";   ///< run name in the report
  bool with_series = false;        ///< JSON: include per-sample errors
  evaluation::EvaluationOptions evaluation;
  bool nearest = false;            ///< nearest-sample association instead of interpolation
};

TrajectoryFormat resolveFormat(const std::string& specific, const std::string& general, const std::string& path) {
  const std::string name = specific.empty() ? general : specific;
  if (name == "auto") return detectTrajectoryFormat(path);
  const auto format = trajectoryFormatFromString(name);
  if (!format) throw InputError(path, 0, "format", "unknown trajectory format '" + name + "' (tum, kitti, euroc, auto)");
  return *format;
}

std::string timeUnit(TrajectoryFormat format, const std::string& times_file) {
  switch (format) {
    case TrajectoryFormat::kTum: return "seconds (TUM)";
    case TrajectoryFormat::kEurocCsv: return "nanoseconds (EuRoC CSV)";
    case TrajectoryFormat::kKitti:
      return times_file.empty() ? "frame index at 10 Hz (KITTI without a times file)"
                                : "seconds (KITTI times file " + times_file + ")";
  }
  return "unknown";
}

Trajectory load(const std::string& path, TrajectoryFormat format, const std::string& times) {
  std::optional<std::filesystem::path> times_path;
  if (!times.empty()) times_path = times;
  return readTrajectory(path, format, times_path);
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string cell(double value, const char* pattern = "%10.4f") {
  if (std::isnan(value)) return "       n/a";
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), pattern, value);
  return buffer;
}

void printTable(std::ostream& out, const evaluation::EvaluationResult& r) {
  char line[256];
  out << "metric               part          unit       count       rmse       mean     median        max\n";
  for (const auto& m : r.metrics) {
    for (int part = 0; part < 2; ++part) {
      const auto& s = part == 0 ? m.translation_stats : m.rotation_stats;
      std::snprintf(line, sizeof(line), "%-20s %-12s %-9s %6zu %s %s %s %s\n", m.name.c_str(),
                    part == 0 ? "translation" : "rotation", (part == 0 ? m.translation_unit : m.rotation_unit).c_str(),
                    s.count, cell(s.count ? s.rmse : kNaN).c_str(), cell(s.count ? s.mean : kNaN).c_str(),
                    cell(s.count ? s.median : kNaN).c_str(), cell(s.count ? s.max : kNaN).c_str());
      out << line;
    }
  }
  const auto* f2f = r.find("frame_to_frame");
  std::snprintf(line, sizeof(line), "paper MAE: translation %.6f m, rotation %.6f deg (RMSE %.6f m, %.6f deg)\n",
                f2f->translation_stats.mean, f2f->rotation_stats.mean, f2f->translation_stats.rmse,
                f2f->rotation_stats.rmse);
  out << line;
  std::snprintf(line, sizeof(line), "KITTI: t_rel %s %%, r_rel %s deg/100m over %zu segments\n",
                cell(r.kitti.t_rel_percent, "%.4f").c_str(), cell(r.kitti.r_rel_deg_per_100m, "%.4f").c_str(),
                r.kitti.segments.size());
  out << line;
  const evaluation::MotionBias& bias = r.motion_bias;
  std::snprintf(line, sizeof(line),
                "motion bias over %zu pairs: heading error %s +- %s deg per pair = %s x true turn %s deg; "
                "step length x %s = %s x true %s m\n",
                bias.pairs, cell(bias.heading_error_mean_deg, "%+.4f").c_str(),
                cell(bias.heading_error_std_deg, "%.4f").c_str(), cell(bias.heading_error_vs_truth.slope, "%+.3f").c_str(),
                cell(bias.heading_error_vs_truth.intercept, "%+.4f").c_str(), cell(bias.step_length_ratio, "%.3f").c_str(),
                cell(bias.step_length_vs_truth.slope, "%.3f").c_str(),
                cell(bias.step_length_vs_truth.intercept, "%+.3f").c_str());
  out << line;
  const auto* ate = r.find("ate");
  std::snprintf(line, sizeof(line), "ATE (%s): translation RMSE %.6f m, rotation RMSE %.6f deg\n",
                evaluation::toString(r.alignment_method).c_str(), ate->translation_stats.rmse,
                ate->rotation_stats.rmse);
  out << line;
  if (r.has_labels) {
    out << "per degradation (per-frame relative error):\n";
    for (const auto& [group, s] : f2f->translation_by_label) {
      std::snprintf(line, sizeof(line), "  %-22s %6zu pairs  MAE %.6f m  %.6f deg\n", group.c_str(), s.count, s.mean,
                    f2f->rotation_by_label.at(group).mean);
      out << line;
    }
  }
}

/// Positions fix an alignment only from three poses on: through two, the rotation about
/// the line joining them is free (Umeyama then returns any, e.g. a 180 deg flip). One pose
/// aligns by its own orientation (se3, posyaw) but says nothing of scale (sim3).
void requireEnoughPosesToAlign(evaluation::AlignmentMethod method, std::size_t poses, const std::string& estimate) {
  if (method == evaluation::AlignmentMethod::kNone || poses >= 3) return;
  if (poses == 1 && method != evaluation::AlignmentMethod::kSim3) return;
  throw InputError(estimate, 0, "--align",
                   evaluation::toString(method) + " alignment on " + std::to_string(poses) +
                       (poses == 1 ? " pose" : " poses") +
                       " is undetermined: it needs at least 3 associated poses (or use --align none)");
}

int run(const EvaluateCliOptions& o) {
  if (!o.json.empty()) requireWritableFile(o.json, "--json");
  if (!o.report.empty()) requireCreatable(std::filesystem::path(o.report) / "report.html", "--report");
  const TrajectoryFormat gt_format = resolveFormat(o.gt_format, o.format, o.gt);
  const TrajectoryFormat est_format = resolveFormat(o.est_format, o.format, o.est);
  const Trajectory gt = load(o.gt, gt_format, o.gt_times);
  const Trajectory est = load(o.est, est_format, o.est_times);
  std::optional<std::vector<FrameLabel>> labels;
  if (!o.labels.empty()) labels = readLabelsCsv(o.labels);

  evaluation::EvaluationOptions options = o.evaluation;
  const auto method = evaluation::alignmentMethodFromString(o.align);
  if (!method) throw InputError("", 0, "--align", "unknown alignment '" + o.align + "' (none, se3, sim3, posyaw)");
  options.alignment = *method;
  options.align_first_n = o.align_first;
  options.association.interpolate = !o.nearest;
  if (o.align_first > 0) requireEnoughPosesToAlign(*method, o.align_first, o.est);

  const evaluation::EvaluationResult result =
      evaluation::evaluate(gt, est, options, labels, {o.gt, timeUnit(gt_format, o.gt_times)},
                           {o.est, timeUnit(est_format, o.est_times)});
  requireEnoughPosesToAlign(result.alignment_method, result.aligned_on, o.est);

  std::cout << "ground truth: " << o.gt << " (" << gt.size() << " poses, " << toString(gt_format) << ")\n"
            << "estimate:     " << o.est << " (" << est.size() << " poses, " << toString(est_format) << ")\n"
            << "associated " << result.association.size() << " of " << est.size() << " estimate poses"
            << (options.association.interpolate ? " (ground truth interpolated)" : " (nearest ground truth)")
            << "; aligned " << evaluation::toString(result.alignment_method) << " on " << result.aligned_on
            << " poses, scale " << result.alignment.scale << "; path " << result.distance_m.back() << " m\n";
  printTable(std::cout, result);

  if (!o.json.empty()) {
    nlohmann::json j = evaluation::toJson(result, o.with_series);
    j["ground_truth"] = o.gt;
    j["estimate"] = o.est;
    writeFileAtomically(o.json, [&](std::ostream& out) { out << j.dump(2) << "\n"; });
    std::cout << "wrote " << o.json << "\n";
  }
  if (!o.report.empty()) {
    report::EvaluationReportOptions report_options;
    report_options.title = "Evaluation of " + o.name;
    report_options.notes = {"Ground truth: " + o.gt + " (" + toString(gt_format) + "); estimate: " + o.est + " (" +
                            toString(est_format) + "); alignment: " + o.align + "."};
    const report::Document doc = report::buildEvaluationReport({{o.name, result}}, report_options);
    const report::WrittenReport written = report::writeReport(doc, o.report);
    std::cout << "wrote report " << written.html.string() << " (" << written.figures.size() << " figures)\n";
    for (const auto& problem : written.plot_problems) std::cerr << "ssf evaluate: warning: " << problem << "\n";
  }
  return 0;
}

}  // namespace

Command registerEvaluate(CLI::App& app) {
  auto options = std::make_shared<EvaluateCliOptions>();
  CLI::App* sub = app.add_subcommand("evaluate", "Score an estimated trajectory against ground truth");
  sub->add_option("--gt", options->gt, "Ground-truth trajectory file")->required()->check(CLI::ExistingFile);
  sub->add_option("--est", options->est, "Estimated trajectory file")->required()->check(CLI::ExistingFile);
  sub->add_option("--format", options->format, "Format of both files: auto, tum, kitti, euroc")->capture_default_str();
  sub->add_option("--gt-format", options->gt_format, "Format of the ground truth (overrides --format)");
  sub->add_option("--est-format", options->est_format, "Format of the estimate (overrides --format)");
  sub->add_option("--gt-times", options->gt_times, "KITTI times file of the ground truth")->check(CLI::ExistingFile);
  sub->add_option("--est-times", options->est_times, "KITTI times file of the estimate")->check(CLI::ExistingFile);
  sub->add_option("--align", options->align, "Alignment: none, se3, sim3, posyaw")->capture_default_str();
  sub->add_option("--align-first", options->align_first, "Align on the first N associated poses (0 = all)")
      ->check(WholeNumber());
  sub->add_option("--labels", options->labels, "Degradation labels CSV (split every metric)")->check(CLI::ExistingFile);
  sub->add_option("--json", options->json, "Write every number as JSON here");
  sub->add_flag("--json-series", options->with_series, "Include per-sample errors and the trajectory in the JSON");
  sub->add_option("--report", options->report, "Write a Markdown + HTML report with plots into this folder");
  sub->add_option("--name", options->name, "Name of the estimate in the report")->capture_default_str();
  auto& e = options->evaluation;
  sub->add_option("--max-dt", e.association.max_time_difference_s, "Association tolerance [s]")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  sub->add_option("--max-gap", e.association.max_interpolation_gap_s, "Longest ground-truth gap to interpolate [s]")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  sub->add_flag("--nearest", options->nearest, "Nearest ground-truth sample instead of interpolation");
  sub->add_option_function<double>(
      "--time-offset", [&e](double seconds) { e.association.estimate_time_offset_ns = secondsToNs(seconds); },
      "Added to estimate stamps [s] (default 0)");
  sub->add_option("--kitti-lengths", e.kitti.segment_lengths_m, "KITTI segment lengths [m]")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--kitti-step", e.kitti.step_frames, "KITTI: a segment start every N frames")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--rpe-delta", e.rpe.deltas_m, "RPE path-length deltas [m]")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_flag("--rpe-all-pairs", e.rpe.all_pairs, "RPE: a pair from every pose (evo --all_pairs)");
  sub->add_option("--rpe-tolerance", e.rpe.relative_tolerance, "RPE all-pairs tolerance, relative to the delta")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  sub->add_flag("--rpe-pairs-from-reference", e.rpe.pairs_from_reference,
                "RPE: pick pairs on the ground truth's path (evo --pairs_from_reference; default: the estimate's)");
  sub->add_option("--label-tolerance", e.label_tolerance_s, "Label-to-pose time tolerance [s]")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  return {sub, [options] { return run(*options); }};
}

}  // namespace ssf::cli
