// The per-frame relative pose error table of the comparison report (the paper's
// metric, with honest baselines beside the estimators; see comparison_parts.h).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <set>

#include "comparison_parts.h"

namespace ssf::report::comparison {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kBest = " ★";

const char* const kDeadReckoning = "imu-dead-reckoning";
const char* const kVisionOnly = "neural-vo";
/// The learned variants the paper compares (vision-only and its three fusions).
bool isPaperVariant(const std::string& name) {
  return name == "neural-vo" || name == "neural-direct" || name == "neural-soft" || name == "neural-hard";
}
bool isInertialVariant(const std::string& name) { return isPaperVariant(name) && name != kVisionOnly; }

/// One row of a per-frame table: a source's errors averaged over the seeds it has.
struct Row {
  std::string label;
  std::string name;           ///< estimator name, or the baseline's name
  std::string start;          ///< the estimator row's start when the experiment has several
  std::string role;           ///< "estimator (family)", "baseline", "baseline (estimator)"
  bool baseline = false;
  bool present = false;       ///< any seed has numbers
  bool judged_failed = false; ///< numbers only from runs the failure criteria failed
  std::size_t seeds = 0;      ///< seeds in the cell
  std::size_t seeds_failed = 0;
  bool has_t = true, has_r = true;
  double t_mean = kNaN, t_rmse = kNaN, t_median = kNaN;
  double r_mean = kNaN, r_rmse = kNaN, r_median = kNaN;
  double pairs = 0.0, missing_t = 0.0, missing_r = 0.0;  ///< per seed, averaged
  double kitti_t_rel = kNaN;  ///< [%] KITTI t_rel of the same runs (estimators only; NaN on short paths)
  std::string reason;         ///< why it has no numbers
};

/// Mean of a statistic over summaries; NaN when any has no samples for it.
template <typename Get>
double meanOf(const std::vector<const evaluation::FrameRelativeErrorSummary*>& list, Get get) {
  if (list.empty()) return kNaN;
  double sum = 0.0;
  for (const auto* s : list) {
    const auto value = get(*s);
    if (!value) return kNaN;
    sum += *value;
  }
  return sum / static_cast<double>(list.size());
}

void fill(Row& row, const std::vector<const evaluation::FrameRelativeErrorSummary*>& list) {
  row.present = !list.empty();
  if (list.empty()) return;
  row.has_t = list.front()->has_translation;
  row.has_r = list.front()->has_rotation;
  using S = evaluation::FrameRelativeErrorSummary;
  using Opt = std::optional<double>;
  auto stat = [](const evaluation::ErrorStatistics& st, double evaluation::ErrorStatistics::*field) {
    return st.count > 0 ? Opt(st.*field) : Opt();
  };
  row.t_mean = meanOf(list, [&](const S& s) { return stat(s.translation_m, &evaluation::ErrorStatistics::mean); });
  row.t_rmse = meanOf(list, [&](const S& s) { return stat(s.translation_m, &evaluation::ErrorStatistics::rmse); });
  row.t_median = meanOf(list, [&](const S& s) { return stat(s.translation_m, &evaluation::ErrorStatistics::median); });
  row.r_mean = meanOf(list, [&](const S& s) { return stat(s.rotation_deg, &evaluation::ErrorStatistics::mean); });
  row.r_rmse = meanOf(list, [&](const S& s) { return stat(s.rotation_deg, &evaluation::ErrorStatistics::rmse); });
  row.r_median = meanOf(list, [&](const S& s) { return stat(s.rotation_deg, &evaluation::ErrorStatistics::median); });
  row.pairs = meanOf(list, [](const S& s) { return Opt(static_cast<double>(s.pairs)); });
  row.missing_t = meanOf(list, [](const S& s) { return Opt(static_cast<double>(s.missing_translation)); });
  row.missing_r = meanOf(list, [](const S& s) { return Opt(static_cast<double>(s.missing_rotation)); });
}

Row estimatorRow(const ComparisonInput& input, const CellRuns& cell, std::size_t e) {
  Row row;
  row.label = input.estimators[e].label;
  row.name = input.estimators[e].name.empty() ? input.estimators[e].label : input.estimators[e].name;
  row.start = input.estimators[e].start;
  row.baseline = row.name == kDeadReckoning;
  row.role = row.baseline ? "baseline (estimator)" : "estimator (" + input.estimators[e].family + ")";
  row.seeds = cell.runs.size();
  std::vector<const ComparisonRun*> ok, evaluated;
  for (const ComparisonRun* r : cell.runs) {
    if (!r->ok) ++row.seeds_failed;
    if (!r->frame_errors) continue;
    evaluated.push_back(r);
    if (r->ok) ok.push_back(r);
  }
  // A run the failure criteria failed (lost track, diverged) still has a meaningful
  // per-frame error; show it, flagged, when no seed succeeded, but never as a winner.
  row.judged_failed = ok.empty() && !evaluated.empty();
  const std::vector<const ComparisonRun*>& chosen = ok.empty() ? evaluated : ok;
  std::vector<const evaluation::FrameRelativeErrorSummary*> summaries;
  double t_rel_sum = 0.0;
  for (const ComparisonRun* r : chosen) {
    summaries.push_back(&*r->frame_errors);
    t_rel_sum += r->t_rel_percent;  // NaN (path too short) stays NaN
  }
  fill(row, summaries);
  if (!chosen.empty()) row.kitti_t_rel = t_rel_sum / static_cast<double>(chosen.size());
  if (!row.present) row.reason = cell.reasons();
  return row;
}

std::vector<Row> baselineRows(const ComparisonInput& input, std::size_t d, std::size_t c) {
  std::vector<std::string> names;
  for (const ComparisonBaseline& b : input.baselines) {
    if (b.dataset == d && b.condition == c && std::find(names.begin(), names.end(), b.name) == names.end()) {
      names.push_back(b.name);
    }
  }
  std::vector<Row> rows;
  for (const std::string& name : names) {
    Row row;
    row.label = row.name = name;
    row.role = "baseline";
    row.baseline = true;
    std::vector<const evaluation::FrameRelativeErrorSummary*> list;
    for (const ComparisonBaseline& b : input.baselines) {
      if (b.dataset == d && b.condition == c && b.name == name) list.push_back(&b.errors);
    }
    row.seeds = list.size();
    fill(row, list);
    rows.push_back(std::move(row));
  }
  return rows;
}

/// Estimators (dead reckoning excepted) in experiment order, then the baselines, then dead reckoning.
std::vector<Row> tableRows(const ComparisonInput& input, const Cells& cells, std::size_t d, std::size_t c) {
  std::vector<Row> rows, dead_reckoning;
  for (std::size_t e = 0; e < input.estimators.size(); ++e) {
    const CellRuns* cell = cells.find(d, c, e);
    if (cell == nullptr) continue;
    Row row = estimatorRow(input, *cell, e);
    (row.baseline ? dead_reckoning : rows).push_back(std::move(row));
  }
  for (Row& row : baselineRows(input, d, c)) rows.push_back(std::move(row));
  for (Row& row : dead_reckoning) rows.push_back(std::move(row));
  return rows;
}

bool anyNumbers(const std::vector<Row>& rows) {
  for (const Row& r : rows) {
    if (r.present) return true;
  }
  return false;
}

std::vector<std::size_t> conditionsWithRows(const ComparisonInput& input, const Cells& cells, std::size_t d) {
  std::set<std::size_t> found;
  for (std::size_t c : cells.conditionsOf(d)) found.insert(c);
  for (const ComparisonBaseline& b : input.baselines) {
    if (b.dataset == d) found.insert(b.condition);
  }
  return {found.begin(), found.end()};
}

double Row::*const kColumns[] = {&Row::t_mean, &Row::t_rmse, &Row::r_mean, &Row::r_rmse};

std::string countText(double value) {
  if (std::isnan(value)) return "n/a";
  return formatNumber(value, value == std::floor(value) ? 0 : 1);
}

/// " (k/n Fail)" when some seeds failed, " (Fail)" when the numbers come from failed runs only.
std::string failText(const Row& row) {
  if (row.judged_failed) return " (Fail)";
  if (row.seeds_failed == 0) return "";
  return " (" + std::to_string(row.seeds_failed) + "/" + std::to_string(row.seeds) + " Fail)";
}

/// The names of the rows whose mean in `field` is above `than`'s (both finite); rows whose
/// numbers come from failed runs only are named with "(Fail)".
std::vector<std::string> beaten(const std::vector<Row>& rows, const Row& than, double Row::*field,
                                bool (*filter)(const Row&)) {
  std::vector<std::string> names;
  for (const Row& r : rows) {
    if (&r == &than || !filter(r) || !r.present) continue;
    if (std::isfinite(r.*field) && std::isfinite(than.*field) && than.*field < r.*field) {
      names.push_back(r.label + (r.judged_failed ? " (Fail)" : ""));
    }
  }
  return names;
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) out += (i == 0 ? "" : i + 1 == names.size() ? " and " : ", ") + names[i];
  return out;
}

bool isEstimatorRow(const Row& r) { return !r.baseline; }

/// "constant velocity (oracle) beats neural-vo and neural-soft on t; ..." for every baseline.
std::string baselineLine(const std::vector<Row>& rows) {
  std::string text;
  for (const Row& b : rows) {
    if (!b.baseline || !b.present) continue;
    std::string part;
    if (b.has_t) {
      const auto names = beaten(rows, b, &Row::t_mean, isEstimatorRow);
      part += names.empty() ? "no estimator on t" : joined(names) + " on t";
    }
    if (b.has_r) {
      const auto names = beaten(rows, b, &Row::r_mean, isEstimatorRow);
      part += std::string(part.empty() ? "" : "; ") + (names.empty() ? "no estimator on r" : joined(names) + " on r");
    }
    text += (text.empty() ? "" : " ") + b.label + (b.judged_failed ? " (Fail)" : "") + " beats " + part + ".";
  }
  return text.empty() ? "" : "Baselines (mean per-frame error): " + text;
}

/// The row of estimator `name` with numbers, also when they come from runs the failure
/// criteria failed (a diverged dead reckoning still has a real per-frame error); with
/// several starts, the one of start `start` (variants compare within one start).
const Row* findRow(const std::vector<Row>& rows, const std::string& name, const std::string& start) {
  for (const Row& r : rows) {
    if (r.name == name && r.start == start && r.present) return &r;
  }
  return nullptr;
}

std::string failedNote(const Row& r) { return r.judged_failed ? "; " + r.label + " runs judged Fail" : std::string(); }

}  // namespace

std::vector<Table> perFrameTables(const ComparisonInput& input, const Cells& cells) {
  std::vector<Table> tables;
  for (std::size_t d = 0; d < input.datasets.size(); ++d) {
    for (std::size_t c : conditionsWithRows(input, cells, d)) {
      const std::vector<Row> rows = tableRows(input, cells, d, c);
      if (!anyNumbers(rows)) continue;
      Table t;
      t.id = safeId("per_frame_" + input.datasets[d].name + "_" + input.conditions[c].name);
      t.title = "Per-frame relative pose error (paper metric) — " + input.datasets[d].name + ", " +
                input.conditions[c].name;
      t.columns = {"estimator", "role", "t mean [m]", "t RMSE [m]", "r mean [deg]", "r RMSE [deg]", "pairs", "missing",
                   "KITTI t_rel [%]"};
      // The winner of each error column among the rows that have it (failed-only rows excluded).
      std::vector<double> best;
      for (double Row::*field : kColumns) {
        double b = std::numeric_limits<double>::infinity();
        for (const Row& r : rows) {
          if (r.present && !r.judged_failed && std::isfinite(r.*field)) b = std::min(b, r.*field);
        }
        best.push_back(b);
      }
      for (const Row& r : rows) {
        std::vector<Cell> row = {r.label, r.role};
        if (!r.present) {
          row.insert(row.end(), {"Fail", "Fail", "Fail", "Fail", "–", "–", "Fail"});
          t.rows.push_back(std::move(row));
          continue;
        }
        for (std::size_t i = 0; i < std::size(kColumns); ++i) {
          const bool is_t = i < 2;
          if ((is_t && !r.has_t) || (!is_t && !r.has_r)) {
            row.push_back(Cell("–"));
            continue;
          }
          Cell cell(r.*kColumns[i], is_t ? 4 : 3);
          if (!r.judged_failed && r.*kColumns[i] == best[i]) cell.text += kBest;
          cell.text += failText(r);
          row.push_back(std::move(cell));
        }
        row.push_back(Cell(countText(r.pairs)));
        const double missing = r.has_t ? r.missing_t : r.missing_r;
        row.push_back(Cell(countText(missing)));
        if (r.baseline && r.role == "baseline") {
          row.push_back(Cell("–"));  // no trajectory to take segments of
        } else {
          Cell cell(r.kitti_t_rel, 3);
          cell.text += failText(r);
          row.push_back(std::move(cell));
        }
        t.rows.push_back(std::move(row));
      }
      t.note = "Per consecutive camera frame pair (k-1, k): T_rel = T_{k-1}^-1 T_k in the previous body frame; "
               "t = |t_est - t_gt| [m], r = angle(R_est^T R_gt) [deg]; mean = the paper's MAE, averaged over seeds. "
               "pairs: frame pairs with ground truth; missing: of them, pairs without an estimate at either end "
               "(counted, not in the means). ★: lowest in its column. –: not estimated. KITTI t_rel: the devkit's segment "
               "metric over the experiment's segment lengths, same runs (n/a when the path is shorter). Baselines "
               "use no estimator: "
               "constant velocity (oracle) predicts each pair with the ground-truth motion of the pair before, so it "
               "reads the truth one frame late and wins wherever the motion is smooth at the frame rate; gyro "
               "integration integrates the condition's (degraded) gyro with zero bias, rotation only, nearly exact "
               "on a clean simulated gyro over one frame pair, while on a real IMU its unmodelled gyro bias "
               "dominates; imu-dead-reckoning starts from the ground-truth state and "
               "integrates the IMU alone, so its t error grows as its velocity drifts.";
      const std::string line = baselineLine(rows);
      if (!line.empty()) t.note += " " + line;
      tables.push_back(std::move(t));
    }
  }
  return tables;
}

std::vector<std::string> perFrameFindings(const ComparisonInput& input, const Cells& cells) {
  std::size_t rotation_checked = 0, translation_checked = 0, kitti_checked = 0;
  std::vector<std::string> rotation_misses, translation_misses, kitti_misses;
  for (std::size_t d = 0; d < input.datasets.size(); ++d) {
    for (std::size_t c : conditionsWithRows(input, cells, d)) {
      const std::vector<Row> rows = tableRows(input, cells, d, c);
      const std::string where = input.datasets[d].name + "/" + input.conditions[c].name;
      for (const Row& r : rows) {
        const Row* vo = findRow(rows, kVisionOnly, r.start);
        if (vo == nullptr || !isInertialVariant(r.name) || !r.present) continue;
        ++rotation_checked;
        if (!(r.r_mean < vo->r_mean)) {
          rotation_misses.push_back(r.label + " on " + where + " (r " + formatNumber(r.r_mean, 3) + " vs " +
                                    formatNumber(vo->r_mean, 3) + " deg" + failedNote(r) + failedNote(*vo) + ")");
        }
      }
      for (const Row& r : rows) {
        const Row* dr = findRow(rows, kDeadReckoning, r.start);
        if (dr == nullptr || !isPaperVariant(r.name) || !r.present) continue;
        ++translation_checked;
        if (!(r.t_mean < dr->t_mean)) {
          translation_misses.push_back(r.label + " on " + where + " (t " + formatNumber(r.t_mean, 4) + " vs " +
                                       formatNumber(dr->t_mean, 4) + " m" + failedNote(r) + failedNote(*dr) + ")");
        }
        if (!std::isfinite(r.kitti_t_rel) || !std::isfinite(dr->kitti_t_rel)) continue;
        ++kitti_checked;
        if (!(r.kitti_t_rel < dr->kitti_t_rel)) {
          kitti_misses.push_back(r.label + " on " + where + " (" + formatNumber(r.kitti_t_rel, 3) + " vs " +
                                 formatNumber(dr->kitti_t_rel, 3) + " %" + failedNote(r) + failedNote(*dr) + ")");
        }
      }
    }
  }
  std::vector<std::string> lines;
  auto summary = [](const std::string& claim, std::size_t checked, const std::vector<std::string>& misses) {
    if (checked == 0) return claim + ": not checked (the experiment lacks the rows it compares).";
    if (misses.empty()) return claim + ": holds in all " + std::to_string(checked) + " comparisons.";
    // The first few exceptions by name (each table's note says why); report.json has every row.
    constexpr std::size_t kNamed = 8;
    std::vector<std::string> named(misses.begin(), misses.begin() + std::min(misses.size(), kNamed));
    if (misses.size() > kNamed) named.push_back(std::to_string(misses.size() - kNamed) + " more (see the tables)");
    return claim + ": fails in " + std::to_string(misses.size()) + " of " + std::to_string(checked) + " — " +
           joined(named) + ".";
  };
  lines.push_back(summary("Every inertial variant (neural-direct, -soft, -hard) beats vision-only (neural-vo) on "
                          "mean rotation error",
                          rotation_checked, rotation_misses));
  lines.push_back(summary("Every variant (neural-vo, -direct, -soft, -hard) beats IMU dead reckoning on mean "
                          "translation error",
                          translation_checked, translation_misses));
  lines.push_back(summary("Every variant beats IMU dead reckoning on KITTI t_rel (segments of the experiment's "
                          "lengths)",
                          kitti_checked, kitti_misses));
  return lines;
}

nlohmann::json perFrameData(const ComparisonInput& input, const Cells& cells) {
  auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t d = 0; d < input.datasets.size(); ++d) {
    for (std::size_t c : conditionsWithRows(input, cells, d)) {
      const std::vector<Row> rows = tableRows(input, cells, d, c);
      if (!anyNumbers(rows)) continue;
      nlohmann::json table = {{"dataset", input.datasets[d].name}, {"condition", input.conditions[c].name},
                              {"rows", nlohmann::json::array()}};
      for (const Row& r : rows) {
        nlohmann::json row = {{"label", r.label}, {"role", r.role}, {"seeds", r.seeds}, {"seeds_failed", r.seeds_failed},
                              {"status", !r.present ? "Fail" : r.judged_failed ? "failed runs only" : "ok"}};
        if (r.present) {
          if (r.has_t) {
            row["t_mean_m"] = number(r.t_mean);
            row["t_rmse_m"] = number(r.t_rmse);
            row["t_median_m"] = number(r.t_median);
            row["missing_translation"] = number(r.missing_t);
          }
          if (r.has_r) {
            row["r_mean_deg"] = number(r.r_mean);
            row["r_rmse_deg"] = number(r.r_rmse);
            row["r_median_deg"] = number(r.r_median);
            row["missing_rotation"] = number(r.missing_r);
          }
          row["pairs"] = number(r.pairs);
          if (!(r.baseline && r.role == "baseline")) row["kitti_t_rel_percent"] = number(r.kitti_t_rel);
        } else {
          row["reason"] = r.reason;
        }
        table["rows"].push_back(std::move(row));
      }
      out.push_back(std::move(table));
    }
  }
  return out;
}

}  // namespace ssf::report::comparison
