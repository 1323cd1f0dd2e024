// The report of an experiment with several starts (experiment/comparison_input.h,
// report/comparison_report.h): a row per estimator and start in every table, the Starts
// section (how and when each start started, ATE side by side, the ratio to the
// ground-truth start), the starts in report.json; and with one start none of it.
#include <gtest/gtest.h>

#include <cmath>

#include "ssf/experiment/comparison_input.h"
#include "ssf/experiment/experiment_yaml.h"
#include "ssf/report/comparison_report.h"
#include "synthetic_grid.h"

namespace ssf::experiment {
namespace {

Experiment parse(const std::string& initialization) {
  return parseExperiment(initialization +
                             "datasets:\n  - {name: car, profile: car}\n  - {name: mav, profile: mav}\n"
                             "conditions: [normal]\nestimators: [msckf, imu-dead-reckoning]\n",
                         "starts.yaml", "/base", {"msckf", "imu-dead-reckoning"});
}

report::ComparisonInput describedInput(const Experiment& x) {
  report::ComparisonInput input;
  describeGrid(x, {test::preparedDataset("car", 5), test::preparedDataset("mav", 5)}, input);
  return input;
}

report::ComparisonRun started(std::size_t d, std::size_t e, const std::string& how, double after_s, double ate) {
  report::ComparisonRun r;
  r.dataset = d;
  r.estimator = e;
  r.seed = 1;
  r.ok = true;
  r.started = how;
  r.started_after_s = after_s;
  r.ate_rmse_m = ate;
  r.t_mae_m = ate / 10.0;
  r.t_rel_percent = r.r_rel_deg_per_100m = std::nan("");
  r.pose_coverage = 1.0;
  return r;
}

report::ComparisonRun neverStarted(std::size_t d, std::size_t e) {
  report::ComparisonRun r;
  r.dataset = d;
  r.estimator = e;
  r.seed = 1;
  r.reason = "never started: imu-dead-reckoning has no dynamic start";
  return r;
}

/// Two starts (ground-truth, dynamic) on car and mav: msckf starts both ways, dead
/// reckoning has no dynamic start.
report::ComparisonInput twoStartInput() {
  report::ComparisonInput input = describedInput(parse("initialization: [ground-truth, dynamic]\n"));
  input.runs = {started(0, 0, "ground-truth", 0.0, 0.1),  started(0, 1, "dynamic", 0.85, 0.25),
                started(0, 2, "ground-truth", 0.0, 2.0),  neverStarted(0, 3),
                started(1, 0, "ground-truth", 0.0, 0.05), started(1, 1, "dynamic", 1.5, 0.04),
                started(1, 2, "ground-truth", 0.0, 1.0),  neverStarted(1, 3)};
  return input;
}

const report::Section* findSection(const report::Document& doc, const std::string& heading) {
  for (const report::Section& s : doc.sections) {
    if (s.heading == heading) return &s;
  }
  return nullptr;
}

const report::Table* findTable(const report::Document& doc, const std::string& id) {
  for (const report::Section& s : doc.sections) {
    for (const report::Table& t : s.tables) {
      if (t.id == id) return &t;
    }
  }
  return nullptr;
}

std::vector<std::string> texts(const std::vector<report::Cell>& row) {
  std::vector<std::string> out;
  for (const report::Cell& c : row) out.push_back(c.text);
  return out;
}

TEST(StartsReport, EveryEstimatorHasARowPerStart) {
  const Experiment x = parse("initialization: [ground-truth, dynamic]\n");
  const report::ComparisonInput input = describedInput(x);
  EXPECT_EQ(input.starts, (std::vector<std::string>{"ground-truth", "dynamic"}));
  ASSERT_EQ(input.estimators.size(), 4u);
  EXPECT_EQ(input.estimators[0].label, "msckf (ground-truth start)");
  EXPECT_EQ(input.estimators[1].label, "msckf (dynamic start)");
  EXPECT_EQ(input.estimators[3].label, "imu-dead-reckoning (dynamic start)");
  EXPECT_EQ(input.estimators[3].name, "imu-dead-reckoning");  // its registered style and family
  EXPECT_EQ(input.estimators[3].family, "classical");
  EXPECT_EQ(input.estimators[3].start, "dynamic");
  EXPECT_EQ(input.estimators[3].base_label, "imu-dead-reckoning");
  RunSpec run;
  run.estimator = 1;
  run.start = 0;
  EXPECT_EQ(reportEstimator(x, run), 2u);
  run.start = 1;
  EXPECT_EQ(reportEstimator(x, run), 3u);
  EXPECT_NE(reportNotes(x)[1].find("once per start (initialization: ground-truth, dynamic)"), std::string::npos)
      << reportNotes(x)[1];
}

TEST(StartsReport, OneStartKeepsTheEstimatorsAsTheyWere) {
  for (const char* initialization : {"", "initialization: auto\n"}) {
    const Experiment x = parse(initialization);
    const report::ComparisonInput input = describedInput(x);
    EXPECT_TRUE(input.starts.empty());
    ASSERT_EQ(input.estimators.size(), 2u);
    EXPECT_EQ(input.estimators[1].label, "imu-dead-reckoning");
    EXPECT_TRUE(input.estimators[1].start.empty());
    RunSpec run;
    run.estimator = 1;
    EXPECT_EQ(reportEstimator(x, run), 1u);
  }
  EXPECT_EQ(reportNotes(parse(""))[1].rfind("Benchmarking mode: every estimator starts from the ground-truth", 0), 0u);
  const std::string self_start = reportNotes(parse("initialization: auto\n"))[1];
  EXPECT_EQ(self_start.rfind("Every estimator starts itself (initialization: auto;", 0), 0u) << self_start;
  report::ComparisonInput input = describedInput(parse(""));
  input.runs = {started(0, 0, "", std::nan(""), 0.1), started(0, 1, "", std::nan(""), 2.0)};
  const report::Document doc = report::buildComparisonReport(input);
  EXPECT_EQ(findSection(doc, "Starts"), nullptr);
  EXPECT_FALSE(doc.data.contains("starts"));
  EXPECT_FALSE(doc.data["runs"][0].contains("started"));
  EXPECT_FALSE(doc.data["estimators"][0].contains("start"));
}

TEST(StartsReport, TheStartsSectionSetsTheStartsSideBySide) {
  const report::Document doc = report::buildComparisonReport(twoStartInput());
  ASSERT_NE(findSection(doc, "Starts"), nullptr);
  const report::Table* t = findTable(doc, "starts");
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->columns, (std::vector<std::string>{"estimator", "dataset", "condition", "started", "after [s]",
                                                  "ATE [m]", "started", "after [s]", "ATE [m]", "ATE / gt start"}));
  ASSERT_EQ(t->column_groups.size(), 3u);
  EXPECT_EQ(t->column_groups[1].label, "ground-truth start");
  EXPECT_EQ(t->column_groups[2].label, "dynamic start");
  EXPECT_EQ(t->column_groups[2].span, 4u);
  ASSERT_EQ(t->rows.size(), 4u);  // per estimator, each dataset
  EXPECT_EQ(texts(t->rows[0]), (std::vector<std::string>{"msckf", "car", "normal", "ground-truth", "0.00", "0.1000",
                                                         "dynamic", "0.85", "0.2500", "2.50"}));
  EXPECT_EQ(texts(t->rows[1]), (std::vector<std::string>{"msckf", "mav", "normal", "ground-truth", "0.00", "0.0500",
                                                         "dynamic", "1.50", "0.0400", "0.80"}));
  EXPECT_EQ(texts(t->rows[2]), (std::vector<std::string>{"imu-dead-reckoning", "car", "normal", "ground-truth", "0.00",
                                                         "2.0000", "never", "–", "Fail", "–"}));
  EXPECT_EQ(t->rule_before_rows, std::vector<std::size_t>{2});  // between the estimators
}

TEST(StartsReport, TablesAndDataNameTheStart) {
  const report::Document doc = report::buildComparisonReport(twoStartInput());
  const report::Table* car = findTable(doc, "table2_car");
  ASSERT_NE(car, nullptr);
  ASSERT_EQ(car->rows.size(), 4u);
  EXPECT_EQ(car->rows[1][0].text, "msckf (dynamic start)");
  EXPECT_EQ(car->rows[3][0].text, "imu-dead-reckoning (dynamic start)");
  EXPECT_EQ(car->rows[3][3].text, "Fail");
  const report::Table* failures = findTable(doc, "failures");
  ASSERT_NE(failures, nullptr);
  ASSERT_EQ(failures->rows.size(), 2u);
  EXPECT_EQ(failures->rows[0][2].text, "imu-dead-reckoning (dynamic start)");
  EXPECT_EQ(doc.data["starts"], nlohmann::json({"ground-truth", "dynamic"}));
  EXPECT_EQ(doc.data["estimators"][1]["start"], "dynamic");
  EXPECT_EQ(doc.data["estimators"][1]["estimator"], "msckf");
  EXPECT_EQ(doc.data["runs"][1]["start"], "dynamic");
  EXPECT_EQ(doc.data["runs"][1]["started"], "dynamic");
  EXPECT_DOUBLE_EQ(doc.data["runs"][1]["started_after_s"].get<double>(), 0.85);
  EXPECT_TRUE(doc.data["runs"][3]["started"].is_null());
  ASSERT_EQ(doc.data["starts_table"].size(), 4u);
  EXPECT_DOUBLE_EQ(doc.data["starts_table"][0]["dynamic start ATE / gt start"].get<double>(), 2.5);
}

}  // namespace
}  // namespace ssf::experiment
