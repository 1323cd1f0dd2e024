// Tables of the comparison report (see comparison_report.h).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <tuple>

#include "comparison_parts.h"

namespace ssf::report {

std::string estimatorFamily(const std::string& name) {
  auto starts = [&name](const char* prefix) { return name.rfind(prefix, 0) == 0; };
  if (name == "msckf" || name == "imu-dead-reckoning" || name == "optimizer-classical") return "classical";
  if (starts("hybrid-") || name == "msckf-learned" || name == "optimizer-full") return "hybrid";
  if (starts("neural-")) return "learned";
  return "other";
}

namespace comparison {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

std::string safeId(std::string text) {
  for (char& c : text) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') c = '_';
  }
  return text;
}

std::size_t CellRuns::ok() const {
  std::size_t n = 0;
  for (const ComparisonRun* r : runs) n += r->ok ? 1 : 0;
  return n;
}

double CellRuns::mean(double ComparisonRun::*field) const {
  double sum = 0.0;
  std::size_t n = 0;
  for (const ComparisonRun* r : runs) {
    if (!r->ok) continue;
    sum += r->*field;
    ++n;
  }
  return n ? sum / static_cast<double>(n) : kNaN;
}

const ComparisonRun* CellRuns::firstOk() const {
  for (const ComparisonRun* r : runs) {
    if (r->ok) return r;
  }
  return nullptr;
}

std::string CellRuns::reasons() const {
  std::vector<std::string> seen;
  for (const ComparisonRun* r : runs) {
    if (r->ok) continue;
    bool duplicate = false;
    for (const std::string& s : seen) duplicate = duplicate || s == r->reason;
    if (!duplicate) seen.push_back(r->reason);
  }
  std::string out;
  for (const std::string& s : seen) out += (out.empty() ? "" : "; ") + s;
  return out;
}

Cells::Cells(const ComparisonInput& input) : input_(&input) {
  for (const ComparisonRun& run : input.runs) cells_[{run.dataset, run.condition, run.estimator}].runs.push_back(&run);
}

const CellRuns* Cells::find(std::size_t dataset, std::size_t condition, std::size_t estimator) const {
  const auto it = cells_.find({dataset, condition, estimator});
  return it == cells_.end() ? nullptr : &it->second;
}

std::vector<std::size_t> Cells::conditionsOfSweep(std::size_t dataset, const std::string& sweep) const {
  std::set<std::size_t> found;
  for (const auto& [key, cell] : cells_) {
    const std::size_t c = std::get<1>(key);
    if (std::get<0>(key) == dataset && input_->conditions[c].sweep == sweep) found.insert(c);
  }
  return {found.begin(), found.end()};
}

std::vector<std::size_t> Cells::conditionsOf(std::size_t dataset) const { return conditionsOfSweep(dataset, ""); }

std::vector<std::size_t> Cells::sweepPointsOf(std::size_t dataset, const std::string& sweep) const {
  std::vector<std::size_t> points = conditionsOfSweep(dataset, sweep);
  std::stable_sort(points.begin(), points.end(), [this](std::size_t a, std::size_t b) {
    return input_->conditions[a].intensity < input_->conditions[b].intensity;
  });
  return points;
}

std::vector<std::string> sweepNames(const ComparisonInput& input) {
  std::vector<std::string> names;
  for (const ComparisonCondition& c : input.conditions) {
    if (!c.sweep.empty() && std::find(names.begin(), names.end(), c.sweep) == names.end()) names.push_back(c.sweep);
  }
  return names;
}

std::vector<std::string> familiesOf(const ComparisonInput& input) {
  std::vector<std::string> out;
  for (const char* family : {"classical", "learned", "hybrid", "other"}) {
    for (const ComparisonEstimator& e : input.estimators) {
      if (e.family == family) {
        out.push_back(family);
        break;
      }
    }
  }
  return out;
}

std::vector<std::size_t> familyRules(const std::vector<std::string>& row_families) {
  std::vector<std::size_t> rules;
  for (std::size_t i = 1; i < row_families.size(); ++i) {
    if (row_families[i] != row_families[i - 1]) rules.push_back(i);
  }
  return rules;
}

namespace {

/// " (1/2 Fail)", " (2 resets)", " (1/2 Fail; 1 reset)": a cell never looks plainly ok
/// when a seed failed or a successful run re-initialized (a degraded run).
std::string failSuffix(const CellRuns& cell) {
  const std::size_t failed = cell.runs.size() - cell.ok();
  std::size_t resets = 0;
  for (const ComparisonRun* r : cell.runs) resets += r->ok ? r->resets : 0;
  std::vector<std::string> parts;
  if (failed > 0) parts.push_back(std::to_string(failed) + "/" + std::to_string(cell.runs.size()) + " Fail");
  if (resets > 0) parts.push_back(std::to_string(resets) + (resets == 1 ? " reset" : " resets"));
  if (parts.empty()) return "";
  return " (" + parts.front() + (parts.size() > 1 ? "; " + parts.back() : std::string()) + ")";
}

}  // namespace

Cell valueCell(const CellRuns* cell, double ComparisonRun::*field, int precision) {
  if (cell == nullptr) return Cell("–");
  if (cell->ok() == 0) return Cell("Fail");
  Cell c(cell->mean(field), precision);
  c.text += failSuffix(*cell);
  return c;
}

Cell paperCell(const CellRuns* cell) {
  if (cell == nullptr) return Cell("–");
  if (cell->ok() == 0) return Cell("Fail");
  return Cell(formatNumber(cell->mean(&ComparisonRun::t_mae_m), 4) + " / " +
              formatNumber(cell->mean(&ComparisonRun::r_mae_deg), 3) + failSuffix(*cell));
}

std::size_t conditionIndex(const ComparisonInput& input, const std::string& name) {
  for (std::size_t c = 0; c < input.conditions.size(); ++c) {
    if (input.conditions[c].name == name) return c;
  }
  return static_cast<std::size_t>(-1);
}

namespace {

std::vector<std::size_t> rulesOf(const ComparisonInput& input) {
  std::vector<std::string> families;
  for (const ComparisonEstimator& e : input.estimators) families.push_back(e.family);
  return familyRules(families);
}

/// Table 1a: each degradation alone, t and r under one header per condition.
Table perKindPaperTable(const ComparisonInput& input, const Cells& cells, std::size_t d,
                        const std::vector<std::size_t>& columns) {
  Table t;
  t.id = safeId("table1_" + input.datasets[d].name + "_paper");
  t.title = "Table 1 — each degradation alone, " + input.datasets[d].name + ": per-frame relative error";
  t.columns = {"estimator"};
  t.column_groups = {{"", 1}};
  for (std::size_t c : columns) {
    t.columns.insert(t.columns.end(), {"t [m]", "r [deg]"});
    t.column_groups.push_back({input.conditions[c].name, 2});
  }
  for (std::size_t e = 0; e < input.estimators.size(); ++e) {
    std::vector<Cell> row = {input.estimators[e].label};
    for (std::size_t c : columns) {
      row.push_back(valueCell(cells.find(d, c, e), &ComparisonRun::t_mae_m, 4));
      row.push_back(valueCell(cells.find(d, c, e), &ComparisonRun::r_mae_deg, 3));
    }
    t.rows.push_back(std::move(row));
  }
  t.rule_before_rows = rulesOf(input);
  t.note = "Mean absolute per-frame relative translation error [m] and rotation error [deg] (the paper's metric), "
           "averaged over seeds. Fail: no seed produced a usable trajectory (see Failures).";
  return t;
}

Table perKindAteTable(const ComparisonInput& input, const Cells& cells, std::size_t d,
                      const std::vector<std::size_t>& columns) {
  Table t;
  t.id = safeId("table1_" + input.datasets[d].name + "_ate");
  t.title = "Table 1b — each degradation alone, " + input.datasets[d].name + ": ATE RMSE [m]";
  t.columns = {"estimator"};
  for (std::size_t c : columns) t.columns.push_back(input.conditions[c].name);
  for (std::size_t e = 0; e < input.estimators.size(); ++e) {
    std::vector<Cell> row = {input.estimators[e].label};
    for (std::size_t c : columns) row.push_back(valueCell(cells.find(d, c, e), &ComparisonRun::ate_rmse_m, 4));
    t.rows.push_back(std::move(row));
  }
  t.rule_before_rows = rulesOf(input);
  t.note = "ATE RMSE [m] after alignment, averaged over seeds.";
  return t;
}

}  // namespace

std::vector<Table> perKindTables(const ComparisonInput& input, const Cells& cells) {
  std::vector<Table> tables;
  for (std::size_t d = 0; d < input.datasets.size(); ++d) {
    if (input.datasets[d].profile != "car") continue;
    std::vector<std::size_t> columns;
    bool has_kind = false;
    for (std::size_t c : cells.conditionsOf(d)) {
      if (input.conditions[c].clean || input.conditions[c].single_kind) columns.push_back(c);
      has_kind = has_kind || input.conditions[c].single_kind;
    }
    if (!has_kind) continue;
    tables.push_back(perKindPaperTable(input, cells, d, columns));
    tables.push_back(perKindAteTable(input, cells, d, columns));
  }
  return tables;
}

std::vector<Table> perProfileTables(const ComparisonInput& input, const Cells& cells) {
  std::vector<Table> tables;
  for (std::size_t d = 0; d < input.datasets.size(); ++d) {
    std::vector<std::size_t> columns;
    for (std::size_t c : cells.conditionsOf(d)) {
      if (!input.conditions[c].single_kind) columns.push_back(c);
    }
    if (columns.empty()) continue;
    Table t;
    t.id = safeId("table2_" + input.datasets[d].name);
    t.title = "Tables 2–4 — " + input.datasets[d].name + " (" + input.datasets[d].profile + " profile)";
    t.columns = {"estimator"};
    t.column_groups = {{"", 1}};
    for (std::size_t c : columns) {
      t.columns.insert(t.columns.end(), {"t [m]", "r [deg]", "ATE [m]"});
      t.column_groups.push_back({input.conditions[c].name, 3});
    }
    for (std::size_t e = 0; e < input.estimators.size(); ++e) {
      std::vector<Cell> row = {input.estimators[e].label};
      for (std::size_t c : columns) {
        const CellRuns* cell = cells.find(d, c, e);
        row.push_back(valueCell(cell, &ComparisonRun::t_mae_m, 4));
        row.push_back(valueCell(cell, &ComparisonRun::r_mae_deg, 3));
        row.push_back(valueCell(cell, &ComparisonRun::ate_rmse_m, 4));
      }
      t.rows.push_back(std::move(row));
    }
    t.rule_before_rows = rulesOf(input);
    t.note = "t, r: mean absolute per-frame relative translation [m] and rotation [deg] error (paper metric); "
             "ATE: RMSE after alignment [m]. Averaged over seeds.";
    tables.push_back(std::move(t));
  }
  return tables;
}

Table familyTable(const ComparisonInput& input, const Cells& cells) {
  std::size_t normal = static_cast<std::size_t>(-1);
  for (std::size_t c = 0; c < input.conditions.size(); ++c) {
    if (input.conditions[c].clean && input.conditions[c].sweep.empty()) {
      normal = c;
      break;
    }
  }
  Table t;
  t.id = "table5_families";
  t.title = "Table 5 — classical vs learned vs hybrid" +
            (normal < input.conditions.size() ? " (" + input.conditions[normal].name + ")" : std::string());
  t.columns = {"estimator", "family"};
  t.column_groups = {{"", 2}};
  for (const ComparisonDataset& d : input.datasets) {
    t.columns.insert(t.columns.end(), {"t / r", "ATE [m]", "t_rel [%]", "r_rel [deg/100m]"});
    t.column_groups.push_back({d.name, 4});
  }
  // Families in a fixed order so classical and learned rows sit together.
  std::vector<std::string> row_families;
  for (const std::string& family : familiesOf(input)) {
    for (std::size_t e = 0; e < input.estimators.size(); ++e) {
      if (input.estimators[e].family != family) continue;
      std::vector<Cell> row = {input.estimators[e].label, input.estimators[e].family};
      for (std::size_t d = 0; d < input.datasets.size(); ++d) {
        const CellRuns* cell = normal < input.conditions.size() ? cells.find(d, normal, e) : nullptr;
        row.push_back(paperCell(cell));
        row.push_back(valueCell(cell, &ComparisonRun::ate_rmse_m, 4));
        row.push_back(valueCell(cell, &ComparisonRun::t_rel_percent, 3));
        row.push_back(valueCell(cell, &ComparisonRun::r_rel_deg_per_100m, 3));
      }
      t.rows.push_back(std::move(row));
      row_families.push_back(family);
    }
  }
  t.rule_before_rows = familyRules(row_families);
  t.note = "t / r: per-frame relative error [m] / [deg]. t_rel, r_rel: KITTI odometry metric over the experiment's "
           "segment lengths (n/a when the path is shorter than the shortest segment).";
  return t;
}

Table failuresTable(const ComparisonInput& input) {
  Table t;
  t.id = "failures";
  t.title = "Failed runs";
  t.columns = {"dataset", "condition", "estimator", "seed", "reason"};
  for (const ComparisonRun& run : input.runs) {
    if (run.ok) continue;
    t.rows.push_back({input.datasets[run.dataset].name, input.conditions[run.condition].name,
                      input.estimators[run.estimator].label, std::to_string(run.seed), run.reason});
  }
  t.note = "A run fails when the estimator throws, never initializes, produces a non-finite pose, loses most "
           "frames, diverges (ATE beyond the experiment's fraction of the path length) or re-initializes more often "
           "than the experiment's failure.max_resets_per_minute.";
  return t;
}

Table degradedTable(const ComparisonInput& input) {
  Table t;
  t.id = "degraded";
  t.title = "Degraded runs: finished, but re-initialized on the way";
  t.columns = {"dataset", "condition", "estimator", "seed", "resets", "what the estimator reported"};
  for (const ComparisonRun& run : input.runs) {
    if (!run.ok || run.resets == 0) continue;
    t.rows.push_back({input.datasets[run.dataset].name, input.conditions[run.condition].name,
                      input.estimators[run.estimator].label, std::to_string(run.seed),
                      Cell(static_cast<double>(run.resets), 0), run.reset_reasons.empty() ? "–" : run.reset_reasons});
  }
  t.note = "Their numbers count in the tables, marked \"(N resets)\"; more re-initializations than the experiment's "
           "failure.max_resets_per_minute (one is always allowed in a sequence shorter than a minute) make a run Fail.";
  return t;
}

Table blankFramesTable(const ComparisonInput& input) {
  // Blank frames are a property of the input, not of the estimator: one row per input.
  std::map<std::tuple<std::size_t, std::size_t, std::uint64_t>, std::size_t> blank;
  for (const ComparisonRun& run : input.runs) {
    if (run.frames_textureless == 0) continue;
    std::size_t& count = blank[{run.dataset, run.condition, run.seed}];
    count = std::max(count, run.frames_textureless);
  }
  Table t;
  t.id = "blank_frames";
  t.title = "Inputs with blank frames (no usable texture)";
  t.columns = {"dataset", "condition", "seed", "frames"};
  for (const auto& [where, count] : blank) {
    const auto& [dataset, condition, seed] = where;
    t.rows.push_back({input.datasets[dataset].name, input.conditions[condition].name, std::to_string(seed),
                      Cell(static_cast<double>(count), 0)});
  }
  t.note = "Frames whose grey levels hardly vary (all black, constant): the camera saw nothing there, and every "
           "estimator ran on regardless. A warning, not a failure; the runs count in the tables.";
  return t;
}

Table robustnessTable(const ComparisonInput& input, const Cells& cells, std::size_t condition) {
  Table t;
  t.id = safeId("robustness_" + input.conditions[condition].name);
  t.title = "Under " + input.conditions[condition].name + ": which estimators failed, and why";
  t.columns = {"estimator", "dataset", "status", "resets", "pose coverage", "reason"};
  for (std::size_t e = 0; e < input.estimators.size(); ++e) {
    for (std::size_t d = 0; d < input.datasets.size(); ++d) {
      const CellRuns* cell = cells.find(d, condition, e);
      if (cell == nullptr) continue;
      const std::size_t ok = cell->ok();
      const std::string status = ok == cell->runs.size() ? "ok"
                                 : ok == 0              ? "Fail"
                                                        : "Fail in " + std::to_string(cell->runs.size() - ok) + "/" +
                                                              std::to_string(cell->runs.size()) + " seeds";
      double resets = 0.0;
      for (const ComparisonRun* r : cell->runs) resets += static_cast<double>(r->resets);
      t.rows.push_back({input.estimators[e].label, input.datasets[d].name, status,
                        Cell(resets / static_cast<double>(cell->runs.size()), 1),
                        valueCell(cell, &ComparisonRun::pose_coverage, 3), cell->reasons()});
    }
  }
  t.note = "resets: failures the estimator detected and recovered from (re-initialization), mean over seeds. "
           "pose coverage: fraction of frames with an evaluated pose.";
  return t;
}

std::vector<Table> perLabelTables(const ComparisonInput& input, const Cells& cells, std::size_t condition) {
  std::vector<Table> tables;
  for (std::size_t d = 0; d < input.datasets.size(); ++d) {
    std::vector<std::string> groups;  // "clean" first, then kinds in label order
    std::set<std::string> seen;
    for (const ComparisonRun& run : input.runs) {
      if (run.dataset != d || run.condition != condition || !run.ok) continue;
      for (const auto& [group, value] : run.by_label) {
        if (group != "all" && seen.insert(group).second) groups.push_back(group);
      }
    }
    if (groups.empty()) continue;
    std::sort(groups.begin(), groups.end(), [](const std::string& a, const std::string& b) {
      return (a == "clean") != (b == "clean") ? a == "clean" : a < b;
    });
    Table t;
    t.id = safeId("by_label_" + input.datasets[d].name + "_" + input.conditions[condition].name);
    t.title = "Per-frame error by degradation under " + input.conditions[condition].name + ", " +
              input.datasets[d].name + ": t [m] / r [deg]";
    t.columns = {"estimator"};
    t.columns.insert(t.columns.end(), groups.begin(), groups.end());
    for (std::size_t e = 0; e < input.estimators.size(); ++e) {
      const CellRuns* cell = cells.find(d, condition, e);
      if (cell == nullptr) continue;
      std::vector<Cell> row = {input.estimators[e].label};
      for (const std::string& group : groups) {
        double t_sum = 0.0, r_sum = 0.0;
        std::size_t n = 0;
        for (const ComparisonRun* r : cell->runs) {
          const auto it = r->ok ? r->by_label.find(group) : r->by_label.end();
          if (it == r->by_label.end()) continue;
          t_sum += it->second.first;
          r_sum += it->second.second;
          ++n;
        }
        row.push_back(cell->ok() == 0 ? Cell("Fail")
                      : n == 0        ? Cell("–")
                                      : Cell(formatNumber(t_sum / n, 4) + " / " + formatNumber(r_sum / n, 3)));
      }
      t.rows.push_back(std::move(row));
    }
    t.note = "Frame pairs grouped by the degradations that touched them (a pair with two kinds counts in both); "
             "mean over the seeds where the estimator succeeded.";
    tables.push_back(std::move(t));
  }
  return tables;
}

}  // namespace comparison
}  // namespace ssf::report
