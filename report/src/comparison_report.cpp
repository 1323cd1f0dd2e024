// Assembles the comparison report (see comparison_report.h).
#include "ssf/report/comparison_report.h"

#include <cmath>

#include "comparison_parts.h"

namespace ssf::report {
namespace {

using comparison::Cells;

nlohmann::json number(double value) { return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(); }

nlohmann::json dataOf(const ComparisonInput& input) {
  nlohmann::json j;
  j["title"] = input.title;
  for (const ComparisonDataset& d : input.datasets) {
    j["datasets"].push_back({{"name", d.name}, {"profile", d.profile}, {"description", d.description}});
  }
  for (const ComparisonCondition& c : input.conditions) {
    nlohmann::json condition = {
        {"name", c.name}, {"description", c.description}, {"clean", c.clean}, {"single_kind", c.single_kind}};
    if (!c.sweep.empty()) condition["sweep"] = {{"name", c.sweep}, {"intensity", c.intensity}, {"label", c.intensity_label}};
    j["conditions"].push_back(std::move(condition));
  }
  for (const ComparisonEstimator& e : input.estimators) {
    j["estimators"].push_back({{"label", e.label}, {"family", e.family}});
  }
  j["skipped_estimators"] = nlohmann::json::array();
  for (const auto& [name, why] : input.skipped_estimators) j["skipped_estimators"].push_back({{"name", name}, {"reason", why}});
  j["skipped_datasets"] = nlohmann::json::array();
  for (const auto& [name, why] : input.skipped_datasets) j["skipped_datasets"].push_back({{"name", name}, {"reason", why}});
  j["runs"] = nlohmann::json::array();
  for (const ComparisonRun& r : input.runs) {
    nlohmann::json run = {{"dataset", input.datasets[r.dataset].name},
                          {"condition", input.conditions[r.condition].name},
                          {"estimator", input.estimators[r.estimator].label},
                          {"seed", r.seed},
                          {"status", !r.ok ? "Fail" : r.resets > 0 ? "degraded" : "ok"},
                          {"reason", r.reason},
                          {"resets", r.resets},
                          {"reset_reasons", r.reset_reasons}};
    if (r.ok) {
      run["paper_t_mae_m"] = number(r.t_mae_m);
      run["paper_r_mae_deg"] = number(r.r_mae_deg);
      run["ate_rmse_m"] = number(r.ate_rmse_m);
      run["kitti_t_rel_percent"] = number(r.t_rel_percent);
      run["kitti_r_rel_deg_per_100m"] = number(r.r_rel_deg_per_100m);
      run["pose_coverage"] = number(r.pose_coverage);
      run["path_length_m"] = number(r.path_length_m);
      for (const auto& [group, tr] : r.by_label) {
        run["by_label"][group] = {{"t_mae_m", number(tr.first)}, {"r_mae_deg", number(tr.second)}};
      }
    }
    j["runs"].push_back(std::move(run));
  }
  return j;
}

/// With several starts: each estimator row's start and each run's (asked for, how, when).
void addStartData(const ComparisonInput& input, nlohmann::json& j) {
  if (input.starts.empty()) return;
  j["starts"] = input.starts;
  for (std::size_t e = 0; e < input.estimators.size(); ++e) {
    j["estimators"][e]["estimator"] = input.estimators[e].base_label;
    j["estimators"][e]["start"] = input.estimators[e].start;
  }
  for (std::size_t i = 0; i < input.runs.size(); ++i) {
    const ComparisonRun& r = input.runs[i];
    j["runs"][i]["start"] = input.estimators[r.estimator].start;
    j["runs"][i]["started"] = r.started.empty() ? nlohmann::json() : nlohmann::json(r.started);
    j["runs"][i]["started_after_s"] = number(r.started_after_s);
  }
}

Section overview(const ComparisonInput& input) {
  Section s;
  s.heading = "Datasets, conditions and estimators";
  Table datasets;
  datasets.id = "datasets";
  datasets.title = "Datasets";
  datasets.columns = {"name", "profile", "description"};
  for (const ComparisonDataset& d : input.datasets) datasets.rows.push_back({d.name, d.profile, d.description});
  Table conditions;
  conditions.id = "conditions";
  conditions.title = "Conditions";
  conditions.columns = {"name", "description"};
  for (const ComparisonCondition& c : input.conditions) conditions.rows.push_back({c.name, c.description});
  Table estimators;
  estimators.id = "estimators";
  estimators.title = "Estimators";
  estimators.columns = {"estimator", "family"};
  for (const ComparisonEstimator& e : input.estimators) estimators.rows.push_back({e.label, e.family});
  s.tables = {datasets, conditions, estimators};
  if (!input.skipped_estimators.empty()) {
    std::string text = "Listed in the experiment but not run:";
    for (const auto& [name, why] : input.skipped_estimators) text += " " + name + " (" + why + ");";
    text.back() = '.';
    s.paragraphs.push_back(text);
  }
  for (const auto& [name, why] : input.skipped_datasets) s.paragraphs.push_back("Dataset " + name + " skipped: " + why + ".");
  return s;
}

Section failures(const ComparisonInput& input, const Cells& cells) {
  Section s;
  s.heading = "Failures";
  std::size_t failed = 0;
  for (const ComparisonRun& r : input.runs) failed += r.ok ? 0 : 1;
  s.paragraphs.push_back(std::to_string(failed) + " of " + std::to_string(input.runs.size()) + " runs failed.");
  const std::size_t all = comparison::conditionIndex(input, "all");
  if (all < input.conditions.size()) {
    std::string text;
    for (std::size_t e = 0; e < input.estimators.size(); ++e) {
      for (std::size_t d = 0; d < input.datasets.size(); ++d) {
        const comparison::CellRuns* cell = cells.find(d, all, e);
        if (cell == nullptr || cell->ok() == cell->runs.size()) continue;
        text += " " + input.estimators[e].label + " on " + input.datasets[d].name + " (" + cell->reasons() + ");";
      }
    }
    s.paragraphs.push_back(text.empty() ? "Under all, every estimator finished on every dataset."
                                        : "Under all, failed:" + text.substr(0, text.size() - 1) + ".");
    s.tables.push_back(comparison::robustnessTable(input, cells, all));
  }
  if (failed > 0) s.tables.push_back(comparison::failuresTable(input));
  std::size_t degraded = 0;
  for (const ComparisonRun& r : input.runs) degraded += r.ok && r.resets > 0 ? 1 : 0;
  s.paragraphs.push_back(degraded == 0 ? "No run that finished re-initialized on the way."
                                       : std::to_string(degraded) + " of the runs that finished re-initialized on the "
                                                                    "way (degraded); they are listed below.");
  if (degraded > 0) s.tables.push_back(comparison::degradedTable(input));
  std::size_t blank = 0;
  for (const ComparisonRun& r : input.runs) blank += r.frames_textureless > 0 ? 1 : 0;
  if (blank > 0) {
    s.paragraphs.push_back(std::to_string(blank) + " runs were fed frames with no usable texture (blank images); "
                                                   "the inputs are listed below.");
    s.tables.push_back(comparison::blankFramesTable(input));
  }
  return s;
}

Section headline(const ComparisonInput& input, const Cells& cells) {
  Section s;
  s.heading = "Headline";
  s.paragraphs = comparison::headlineSentences(input, cells);
  s.tables.push_back(comparison::headlineTable(input, cells));
  return s;
}

/// The rows of a table as JSON objects keyed by column (CSV-like, numbers where they are numbers).
nlohmann::json rowsOf(const Table& table) {
  const std::vector<std::string> keys = flatColumnNames(table);
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& row : table.rows) {
    nlohmann::json r;
    for (std::size_t i = 0; i < row.size(); ++i) r[keys[i]] = row[i].number ? number(*row[i].number) : nlohmann::json(row[i].text);
    rows.push_back(std::move(r));
  }
  return rows;
}

Section starts(const ComparisonInput& input, const Cells& cells) {
  Section s;
  s.heading = "Starts";
  s.paragraphs.push_back("Each estimator ran once per start; the tables above have a row per estimator and start. "
                         "Here, per estimator, dataset and condition: how each start started, when, and the ATE of "
                         "each start side by side.");
  s.tables.push_back(comparison::startsTable(input, cells));
  return s;
}

Section robustnessCurves(const ComparisonInput& input, const Cells& cells) {
  Section s;
  s.heading = "Robustness curves — error against degradation intensity";
  s.tables = comparison::sweepTables(input, cells);
  s.figures = comparison::sweepFigures(input, cells);
  s.paragraphs.push_back("Each sweep runs one degradation (or preset) at increasing rates; a filter that fails "
                         "abruptly shows as a Fail share jumping to 1, graceful degradation as a slowly rising error.");
  return s;
}

}  // namespace

Document buildComparisonReport(const ComparisonInput& input) {
  const Cells cells(input);
  Document doc;
  doc.title = input.title;
  doc.paragraphs = input.notes;
  const Section headline_section = headline(input, cells);
  doc.sections.push_back(headline_section);
  doc.sections.push_back(overview(input));

  Section table1;
  table1.heading = "Table 1 — each degradation alone (car profile)";
  table1.tables = comparison::perKindTables(input, cells);
  if (table1.tables.empty()) table1.paragraphs.push_back("No single-kind condition was run on a car-profile dataset.");
  doc.sections.push_back(std::move(table1));

  Section table2;
  table2.heading = "Tables 2–4 — normal, vision and all, per profile";
  table2.tables = comparison::perProfileTables(input, cells);
  doc.sections.push_back(std::move(table2));

  Section table5;
  table5.heading = "Table 5 — classical vs learned";
  table5.tables = {comparison::familyTable(input, cells)};
  doc.sections.push_back(std::move(table5));
  const Section starts_section = input.starts.empty() ? Section{} : starts(input, cells);
  if (!input.starts.empty()) doc.sections.push_back(starts_section);

  Section per_frame;
  per_frame.heading = "Per-frame relative pose error (paper metric)";
  per_frame.tables = comparison::perFrameTables(input, cells);
  per_frame.paragraphs = comparison::perFrameFindings(input, cells);
  if (!per_frame.tables.empty()) doc.sections.push_back(std::move(per_frame));

  doc.sections.push_back(failures(input, cells));

  const std::size_t all = comparison::conditionIndex(input, "all");
  if (all < input.conditions.size()) {
    Section split;
    split.heading = "Per degradation under all";
    split.tables = comparison::perLabelTables(input, cells, all);
    if (!split.tables.empty()) doc.sections.push_back(std::move(split));
  }

  if (!comparison::sweepNames(input).empty()) doc.sections.push_back(robustnessCurves(input, cells));

  Section trajectories;
  trajectories.heading = "Fig. 3 — trajectories per condition";
  trajectories.figures = comparison::trajectoryFigures(input, cells);
  doc.sections.push_back(std::move(trajectories));

  Section distance;
  distance.heading = "Error over distance";
  distance.figures = comparison::errorOverDistanceFigures(input, cells);
  doc.sections.push_back(std::move(distance));

  Section masks;
  masks.heading = "Fig. 4 and Fig. 5 — fusion masks";
  masks.figures = comparison::selectionByLabelFigures(input, cells);
  for (Figure& f : comparison::selectionBySpeedFigures(input, cells)) masks.figures.push_back(std::move(f));
  if (masks.figures.empty()) {
    masks.paragraphs.push_back("No estimator in this comparison wrote per-frame learned measurements, so there are "
                               "no selection rates to show (learned and hybrid estimators write them).");
  }
  doc.sections.push_back(std::move(masks));
  doc.data = dataOf(input);
  addStartData(input, doc.data);
  if (!input.starts.empty()) doc.data["starts_table"] = rowsOf(starts_section.tables.front());
  doc.data["headline"] = {{"sentences", headline_section.paragraphs}, {"rows", rowsOf(headline_section.tables.front())}};
  if (const nlohmann::json per_frame_data = comparison::perFrameData(input, cells); !per_frame_data.empty()) {
    doc.data["per_frame"] = per_frame_data;
  }
  return doc;
}

}  // namespace ssf::report
