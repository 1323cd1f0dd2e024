#include "ssf/report/evaluation_report.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

#include "ssf/evaluation/evaluation_json.h"

namespace ssf::report {
namespace {

using evaluation::ErrorStatistics;
using evaluation::EvaluationResult;
using evaluation::Metric;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const char* kAxisNames[3] = {"x", "y", "z"};
// Colour-blind-safe palette (Okabe-Ito) for the runs; ground truth is black.
const char* kPalette[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#F0E442"};

std::string runColor(std::size_t i) { return kPalette[i % (sizeof(kPalette) / sizeof(kPalette[0]))]; }

double meanOrNaN(const ErrorStatistics& s) { return s.count ? s.mean : kNaN; }
double rmseOrNaN(const ErrorStatistics& s) { return s.count ? s.rmse : kNaN; }

Table summaryTable(const std::vector<EvaluatedRun>& runs) {
  Table t;
  t.id = "summary";
  t.title = "Summary";
  t.columns = {"run", "pairs", "align", "ATE t RMSE [m]", "ATE r RMSE [deg]", "MAE t [m]", "MAE r [deg]",
               "KITTI t_rel [%]", "KITTI r_rel [deg/100m]"};
  std::vector<std::string> rpe_names;
  for (const auto& m : runs.front().result.metrics) {
    if (m.name.rfind("rpe_", 0) == 0) {
      rpe_names.push_back(m.name);
      t.columns.push_back(m.name + " t RMSE [m]");
    }
  }
  for (const auto& run : runs) {
    const EvaluationResult& r = run.result;
    const Metric* ate = r.find("ate");
    const Metric* f2f = r.find("frame_to_frame");
    std::vector<Cell> row = {run.name,
                             std::to_string(r.association.size()),
                             evaluation::toString(r.alignment_method),
                             Cell(rmseOrNaN(ate->translation_stats), 4),
                             Cell(rmseOrNaN(ate->rotation_stats), 3),
                             Cell(meanOrNaN(f2f->translation_stats), 5),
                             Cell(meanOrNaN(f2f->rotation_stats), 4),
                             Cell(r.kitti.t_rel_percent, 3),
                             Cell(r.kitti.r_rel_deg_per_100m, 3)};
    for (const auto& name : rpe_names) {
      const Metric* m = r.find(name);
      row.emplace_back(m != nullptr ? rmseOrNaN(m->translation_stats) : kNaN, 4);
    }
    t.rows.push_back(std::move(row));
  }
  t.note = "ATE after alignment (positions only, Umeyama / position+yaw). MAE = mean absolute per-frame relative "
           "pose error (the paper's metric). KITTI: devkit definition, n/a when the path is shorter than the "
           "shortest segment length. RPE pairs by path length as evo_rpe picks them (on the aligned estimate unless configured otherwise).";
  return t;
}

Table statisticsTable(const EvaluatedRun& run, std::size_t index) {
  Table t;
  t.id = "statistics_" + std::to_string(index);
  t.title = "All statistics: " + run.name;
  t.columns = {"metric", "part", "unit", "count", "rmse", "mean", "median", "std", "min", "max"};
  for (const auto& m : run.result.metrics) {
    for (int part = 0; part < 2; ++part) {
      const ErrorStatistics& s = part == 0 ? m.translation_stats : m.rotation_stats;
      const auto value = [&s](double v) { return Cell(s.count ? v : kNaN, 5); };
      t.rows.push_back({m.name, part == 0 ? "translation" : "rotation", part == 0 ? m.translation_unit : m.rotation_unit,
                        std::to_string(s.count), value(s.rmse), value(s.mean), value(s.median), value(s.std),
                        value(s.min), value(s.max)});
    }
  }
  return t;
}

std::vector<std::string> labelGroups(const std::vector<EvaluatedRun>& runs, const std::string& metric) {
  std::set<std::string> names;
  for (const auto& run : runs) {
    if (const Metric* m = run.result.find(metric)) {
      for (const auto& [group, stats] : m->translation_by_label) names.insert(group);
    }
  }
  std::vector<std::string> ordered;
  for (const char* first : {"all", "clean"}) {
    if (names.erase(first)) ordered.emplace_back(first);
  }
  ordered.insert(ordered.end(), names.begin(), names.end());
  return ordered;
}

Table degradationTable(const std::vector<EvaluatedRun>& runs, const std::vector<std::string>& groups) {
  Table t;
  t.id = "by_degradation";
  t.title = "Per degradation (per-frame relative error and ATE)";
  t.columns = {"run", "group", "frames", "MAE t [m]", "MAE r [deg]", "RMSE t [m]", "ATE t RMSE [m]", "ATE r RMSE [deg]"};
  for (const auto& run : runs) {
    const Metric* f2f = run.result.find("frame_to_frame");
    const Metric* ate = run.result.find("ate");
    for (const auto& g : groups) {
      const auto it = f2f->translation_by_label.find(g);
      if (it == f2f->translation_by_label.end()) continue;
      const auto ate_t = ate->translation_by_label.find(g);
      const auto ate_r = ate->rotation_by_label.find(g);
      t.rows.push_back({run.name, g, std::to_string(it->second.count), Cell(it->second.mean, 5),
                        Cell(f2f->rotation_by_label.at(g).mean, 4), Cell(it->second.rmse, 5),
                        Cell(ate_t != ate->translation_by_label.end() ? ate_t->second.rmse : kNaN, 4),
                        Cell(ate_r != ate->rotation_by_label.end() ? ate_r->second.rmse : kNaN, 3)});
    }
  }
  t.note = "A frame pair belongs to every degradation applied to its second frame; 'clean' pairs had none.";
  return t;
}

Table kittiTable(const std::vector<EvaluatedRun>& runs) {
  Table t;
  t.id = "kitti_per_length";
  t.title = "KITTI odometry error per segment length";
  t.columns = {"run", "length [m]", "segments", "t_rel [%]", "r_rel [deg/100m]"};
  for (const auto& run : runs) {
    for (const auto& l : run.result.kitti.per_length) {
      t.rows.push_back({run.name, Cell(l.length_m, 0), std::to_string(l.segment_count), Cell(l.t_rel_percent, 3),
                        Cell(l.r_rel_deg_per_100m, 3)});
    }
  }
  return t;
}

}  // namespace

std::pair<int, int> topViewAxes(const std::vector<SE3>& ground_truth) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const auto& T : ground_truth) {
    lo = lo.cwiseMin(T.translation());
    hi = hi.cwiseMax(T.translation());
  }
  const Eigen::Vector3d extent = ground_truth.empty() ? Eigen::Vector3d(1, 1, 0) : Eigen::Vector3d(hi - lo);
  int smallest = 2;  // ties keep z as "up"
  for (int a = 1; a >= 0; --a) {
    if (extent(a) < extent(smallest)) smallest = a;
  }
  const int first = smallest == 0 ? 1 : 0;
  const int second = smallest == 2 ? 1 : 2;
  return {first, second};
}

Document buildEvaluationReport(const std::vector<EvaluatedRun>& runs, const EvaluationReportOptions& options) {
  if (runs.empty()) throw std::invalid_argument("buildEvaluationReport: no runs");
  Document doc;
  doc.title = options.title;
  doc.paragraphs = options.notes;
  const EvaluationResult& first = runs.front().result;

  Section summary;
  summary.heading = "Summary";
  summary.tables.push_back(summaryTable(runs));
  doc.sections.push_back(std::move(summary));

  // Trajectories and errors over distance.
  Section trajectories;
  trajectories.heading = "Trajectories";
  {
    const auto [ax, ay] = topViewAxes(first.association.T_W_B_gt);
    LinePlot top;
    top.title = "Top view (estimates aligned: " + evaluation::toString(first.alignment_method) + ")";
    top.x_label = std::string(kAxisNames[ax]) + " [m]";
    top.y_label = std::string(kAxisNames[ay]) + " [m]";
    top.equal_axes = true;
    Series gt{"ground truth", {}, {}, Series::Style::kDashed, "black"};
    for (const auto& T : first.association.T_W_B_gt) {
      gt.x.push_back(T.translation()(ax));
      gt.y.push_back(T.translation()(ay));
    }
    top.series.push_back(std::move(gt));
    for (std::size_t i = 0; i < runs.size(); ++i) {
      Series s{runs[i].name, {}, {}, Series::Style::kLine, runColor(i)};
      for (const auto& T : runs[i].result.T_W_B_est_aligned) {
        s.x.push_back(T.translation()(ax));
        s.y.push_back(T.translation()(ay));
      }
      top.series.push_back(std::move(s));
    }
    trajectories.figures.push_back({"top_view", "Top view of the ground truth (black, dashed) and the aligned estimates.", top});
  }
  {
    LinePlot ate;
    ate.title = "Absolute translation error over travelled distance";
    ate.x_label = "travelled distance (ground truth) [m]";
    ate.y_label = "ATE translation [m]";
    LinePlot f2f;
    f2f.title = "Per-frame relative translation error over travelled distance";
    f2f.x_label = ate.x_label;
    f2f.y_label = "relative translation error [m]";
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const Metric* a = runs[i].result.find("ate");
      ate.series.push_back({runs[i].name, a->distance_m, a->translation, Series::Style::kLine, runColor(i)});
      const Metric* f = runs[i].result.find("frame_to_frame");
      f2f.series.push_back({runs[i].name, f->distance_m, f->translation, Series::Style::kPoints, runColor(i)});
    }
    trajectories.figures.push_back({"ate_over_distance", "ATE (translation) of every associated pose against the "
                                                         "ground truth's travelled distance.", ate});
    trajectories.figures.push_back({"frame_error_over_distance", "Per-frame relative translation error (the paper's "
                                                                 "metric, one point per frame pair).", f2f});
  }
  doc.sections.push_back(std::move(trajectories));

  // KITTI per length.
  Section kitti;
  kitti.heading = "KITTI odometry metric";
  kitti.tables.push_back(kittiTable(runs));
  {
    BarChart bars;
    bars.title = "KITTI translation error per segment length";
    bars.y_label = "t_rel [%]";
    std::set<double> lengths;
    for (const auto& run : runs) {
      for (const auto& l : run.result.kitti.per_length) lengths.insert(l.length_m);
    }
    for (const double l : lengths) bars.categories.push_back(formatNumber(l, 0) + " m");
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const auto& run = runs[i];
      BarChart::Group g{run.name, {}, runColor(i)};
      for (const double l : lengths) {
        double v = kNaN;
        for (const auto& s : run.result.kitti.per_length) {
          if (s.length_m == l) v = s.t_rel_percent;
        }
        g.values.push_back(v);
      }
      bars.groups.push_back(std::move(g));
    }
    if (lengths.empty()) {
      kitti.paragraphs.emplace_back("No segment fits: the ground-truth path is shorter than the shortest segment "
                                    "length (configure shorter lengths for short sequences).");
    } else {
      kitti.figures.push_back({"kitti_per_length", "Mean KITTI t_rel per segment length.", bars});
    }
  }
  doc.sections.push_back(std::move(kitti));

  // Per degradation.
  const bool any_labels = std::any_of(runs.begin(), runs.end(), [](const EvaluatedRun& r) { return r.result.has_labels; });
  if (any_labels) {
    Section deg;
    deg.heading = "Per degradation";
    const std::vector<std::string> groups = labelGroups(runs, "frame_to_frame");
    deg.tables.push_back(degradationTable(runs, groups));
    BarChart t_bars;
    t_bars.title = "Per-frame relative translation error per degradation (MAE)";
    t_bars.y_label = "MAE translation [m]";
    t_bars.categories = groups;
    BarChart r_bars = t_bars;
    r_bars.title = "Per-frame relative rotation error per degradation (MAE)";
    r_bars.y_label = "MAE rotation [deg]";
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const auto& run = runs[i];
      const Metric* f = run.result.find("frame_to_frame");
      BarChart::Group gt{run.name, {}, runColor(i)};
      BarChart::Group gr{run.name, {}, runColor(i)};
      for (const auto& g : groups) {
        const auto it = f->translation_by_label.find(g);
        gt.values.push_back(it != f->translation_by_label.end() ? it->second.mean : kNaN);
        const auto jt = f->rotation_by_label.find(g);
        gr.values.push_back(jt != f->rotation_by_label.end() ? jt->second.mean : kNaN);
      }
      t_bars.groups.push_back(std::move(gt));
      r_bars.groups.push_back(std::move(gr));
    }
    deg.figures.push_back({"degradation_translation", "Mean per-frame translation error, grouped by degradation.", t_bars});
    deg.figures.push_back({"degradation_rotation", "Mean per-frame rotation error, grouped by degradation.", r_bars});
    doc.sections.push_back(std::move(deg));
  }

  Section details;
  details.heading = "All statistics";
  details.paragraphs.emplace_back("Statistics as evo prints them: rmse, mean, median, population std, min, max.");
  for (std::size_t i = 0; i < runs.size(); ++i) details.tables.push_back(statisticsTable(runs[i], i));
  doc.sections.push_back(std::move(details));

  nlohmann::json data;
  data["title"] = options.title;
  data["runs"] = nlohmann::json::array();
  for (const auto& run : runs) {
    nlohmann::json j = evaluation::toJson(run.result, true);
    j["name"] = run.name;
    data["runs"].push_back(std::move(j));
  }
  doc.data = std::move(data);
  return doc;
}

}  // namespace ssf::report
