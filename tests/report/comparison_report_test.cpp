// The comparison report (report/comparison_report.h) from hand-made results: cells
// average the successful seeds, say Fail when none succeeded and how many failed
// otherwise; Table 1 takes the car profile's single-kind columns; Table 5 groups
// families; failures under `all` are listed with their reasons.
#include <gtest/gtest.h>

#include <cmath>

#include "ssf/report/comparison_report.h"

namespace ssf::report {
namespace {

ComparisonRun run(std::size_t d, std::size_t c, std::size_t e, std::uint64_t seed, double t, double r, double ate) {
  ComparisonRun x;
  x.dataset = d;
  x.condition = c;
  x.estimator = e;
  x.seed = seed;
  x.ok = true;
  x.t_mae_m = t;
  x.r_mae_deg = r;
  x.ate_rmse_m = ate;
  x.t_rel_percent = std::nan("");
  x.r_rel_deg_per_100m = std::nan("");
  x.pose_coverage = 1.0;
  return x;
}

ComparisonRun failed(std::size_t d, std::size_t c, std::size_t e, std::uint64_t seed, const std::string& why) {
  ComparisonRun x;
  x.dataset = d;
  x.condition = c;
  x.estimator = e;
  x.seed = seed;
  x.reason = why;
  return x;
}

ComparisonInput sampleInput() {
  ComparisonInput in;
  in.datasets = {{"car", "car", "simulated car"}, {"mav", "mav", "simulated mav"}};
  in.conditions = {{"normal", "clean", true, false}, {"all", "all seven", false, false},
                   {"occlusion", "one kind", false, true}};
  in.estimators = {{"neural-soft", "learned"}, {"msckf", "classical"}};
  in.skipped_estimators = {{"hybrid-soft", "not registered in this build of ssf"}};
  // car: normal, all (2 seeds), occlusion (2 seeds); mav: normal, all.
  in.runs = {run(0, 0, 0, 1, 0.010, 0.10, 0.5), run(0, 0, 1, 1, 0.020, 0.20, 1.0),
             run(0, 1, 0, 1, 0.030, 0.30, 2.0), run(0, 1, 0, 2, 0.050, 0.50, 4.0),
             run(0, 1, 1, 1, 0.040, 0.40, 3.0), failed(0, 1, 1, 2, "diverged: ATE RMSE 90.00 m over a 100.0 m path"),
             failed(0, 2, 0, 1, "never initialized"), failed(0, 2, 0, 2, "never initialized"),
             run(0, 2, 1, 1, 0.011, 0.11, 0.6), run(0, 2, 1, 2, 0.013, 0.13, 0.8),
             run(1, 0, 0, 1, 0.001, 0.01, 0.05), run(1, 0, 1, 1, 0.002, 0.02, 0.06),
             run(1, 1, 0, 1, 0.003, 0.03, 0.07), run(1, 1, 1, 1, 0.004, 0.04, 0.08)};
  return in;
}

const Table* findTable(const Document& doc, const std::string& id) {
  for (const Section& s : doc.sections) {
    for (const Table& t : s.tables) {
      if (t.id == id) return &t;
    }
  }
  return nullptr;
}

std::size_t column(const Table& t, const std::string& name) {
  for (std::size_t i = 0; i < t.columns.size(); ++i) {
    if (t.columns[i] == name) return i;
  }
  ADD_FAILURE() << "no column " << name << " in " << t.id;
  return 0;
}

TEST(ComparisonReport, Table1AveragesSeedsAndMarksFail) {
  const Document doc = buildComparisonReport(sampleInput());
  const Table* t = findTable(doc, "table1_car_paper");
  ASSERT_NE(t, nullptr);
  // Columns: t and r under the clean condition and the single-kind ones, not `all`.
  EXPECT_EQ(t->columns, (std::vector<std::string>{"estimator", "t [m]", "r [deg]", "t [m]", "r [deg]"}));
  ASSERT_EQ(t->column_groups.size(), 3u);
  EXPECT_EQ(t->column_groups[1].label, "normal");
  EXPECT_EQ(t->column_groups[2].label, "occlusion");
  EXPECT_EQ(t->column_groups[2].span, 2u);
  ASSERT_EQ(t->rows.size(), 2u);
  EXPECT_EQ(t->rows[0][0].text, "neural-soft");
  EXPECT_EQ(t->rows[0][1].text, "0.0100");
  EXPECT_EQ(t->rows[0][2].text, "0.100");
  EXPECT_EQ(t->rows[0][3].text, "Fail");                // both seeds failed
  EXPECT_EQ(t->rows[1][3].text, "0.0120");              // mean of 0.011 and 0.013
  EXPECT_EQ(t->rows[1][4].text, "0.120");
  // learned then classical: a rule between the families.
  EXPECT_EQ(t->rule_before_rows, (std::vector<std::size_t>{1}));
  // No Table 1 for the MAV: it ran no single-kind condition.
  EXPECT_EQ(findTable(doc, "table1_mav_paper"), nullptr);
  const Table* ate = findTable(doc, "table1_car_ate");
  ASSERT_NE(ate, nullptr);
  ASSERT_TRUE(ate->rows[1][2].number.has_value());
  EXPECT_DOUBLE_EQ(*ate->rows[1][2].number, 0.7);
}

TEST(ComparisonReport, PerProfileTablesCountPartialFailures) {
  const Document doc = buildComparisonReport(sampleInput());
  const Table* car = findTable(doc, "table2_car");
  ASSERT_NE(car, nullptr);
  // Conditions are column groups over t / r / ATE; flattened names keep "all t [m]".
  ASSERT_EQ(car->column_groups.size(), 3u);
  EXPECT_EQ(car->column_groups[2].label, "all");
  const std::size_t all_t = 4;  // estimator, normal t / r / ATE, then all t
  // neural-soft: mean over both seeds; msckf: seed 2 failed -> seed 1 alone, flagged.
  EXPECT_DOUBLE_EQ(*car->rows[0][all_t].number, 0.04);
  EXPECT_EQ(car->rows[1][all_t].text, "0.0400 (1/2 Fail)");
  EXPECT_EQ(car->columns.size(), 1u + 3u * 2u);  // normal and all; occlusion belongs to Table 1
  EXPECT_NE(findTable(doc, "table2_mav"), nullptr);
}

TEST(ComparisonReport, FamiliesAndFailuresUnderAll) {
  const Document doc = buildComparisonReport(sampleInput());
  const Table* t5 = findTable(doc, "table5_families");
  ASSERT_NE(t5, nullptr);
  EXPECT_EQ(t5->rows[0][0].text, "msckf");  // classical rows first
  EXPECT_EQ(t5->rows[0][1].text, "classical");
  EXPECT_EQ(t5->rows[1][1].text, "learned");
  EXPECT_EQ(t5->rows[0][column(*t5, "t_rel [%]")].text, "n/a");

  const Table* failures = findTable(doc, "failures");
  ASSERT_NE(failures, nullptr);
  ASSERT_EQ(failures->rows.size(), 3u);
  EXPECT_EQ(failures->rows[0][1].text, "all");
  EXPECT_EQ(failures->rows[0][2].text, "msckf");
  EXPECT_NE(failures->rows[0][4].text.find("diverged"), std::string::npos);

  const Table* robust = findTable(doc, "robustness_all");
  ASSERT_NE(robust, nullptr);
  bool found = false;
  for (const auto& row : robust->rows) {
    if (row[0].text == "msckf" && row[1].text == "car") {
      EXPECT_EQ(row[2].text, "Fail in 1/2 seeds");
      EXPECT_NE(row[5].text.find("diverged"), std::string::npos);
      found = true;
    }
  }
  EXPECT_TRUE(found);
  // The skipped estimator is named with its reason.
  bool skipped_noted = false;
  for (const Section& s : doc.sections) {
    for (const std::string& p : s.paragraphs) skipped_noted = skipped_noted || p.find("hybrid-soft (not registered") != std::string::npos;
  }
  EXPECT_TRUE(skipped_noted);
  EXPECT_EQ(doc.data["runs"].size(), 14u);
  EXPECT_EQ(doc.data["runs"][5]["status"], "Fail");
}

TEST(ComparisonReport, BlankFramesAreListedOncePerInput) {
  ComparisonInput in = sampleInput();
  EXPECT_EQ(findTable(buildComparisonReport(in), "blank_frames"), nullptr);  // none: no table
  in.runs[2].frames_textureless = 40;  // car / all / seed 1, fed to both estimators
  in.runs[4].frames_textureless = 40;
  const Document doc = buildComparisonReport(in);
  const Table* blank = findTable(doc, "blank_frames");
  ASSERT_NE(blank, nullptr);
  ASSERT_EQ(blank->rows.size(), 1u);
  EXPECT_EQ(blank->rows[0][0].text, "car");
  EXPECT_EQ(blank->rows[0][1].text, "all");
  EXPECT_EQ(blank->rows[0][3].text, "40");
}

TEST(ComparisonReport, FamilyNames) {
  EXPECT_EQ(estimatorFamily("msckf"), "classical");
  EXPECT_EQ(estimatorFamily("optimizer-classical"), "classical");
  EXPECT_EQ(estimatorFamily("neural-vo"), "learned");
  EXPECT_EQ(estimatorFamily("hybrid-hard"), "hybrid");
  EXPECT_EQ(estimatorFamily("msckf-learned"), "hybrid");
}

}  // namespace
}  // namespace ssf::report

namespace ssf::report {
namespace {

TEST(ComparisonReport, MaskFiguresWhenMeasurementsExist) {
  ComparisonInput in = sampleInput();
  Document without = buildComparisonReport(in);
  bool noted = false;
  for (const Section& s : without.sections) {
    for (const std::string& p : s.paragraphs) noted = noted || p.find("no selection rates") != std::string::npos;
  }
  EXPECT_TRUE(noted);

  // neural-soft on the MAV under all (run index 12) and normal (10) with mask summaries.
  evaluation::MaskAnalysis masks;
  evaluation::SelectionRates clean{10, 10, 0.9, 10, 0.5};
  evaluation::SelectionRates occluded{4, 4, 0.2, 4, 0.8};
  masks.by_label = {{"clean", clean}, {"occlusion", occluded}};
  masks.by_angular_speed = {{0.0, 10.0, clean}, {10.0, 20.0, occluded}};
  masks.by_linear_speed = {{0.0, 1.0, clean}};
  for (std::size_t i : {std::size_t{10}, std::size_t{12}}) {
    in.runs[i].figures = RunFigureData{};
    in.runs[i].figures->masks = masks;
  }
  const Document doc = buildComparisonReport(in);
  const Figure* by_label = nullptr;
  std::size_t speed_figures = 0;
  for (const Section& s : doc.sections) {
    for (const Figure& f : s.figures) {
      if (f.id == "selection_mav_all_neural-soft") by_label = &f;
      speed_figures += f.id.rfind("masks_", 0) == 0 ? 1 : 0;
    }
  }
  ASSERT_NE(by_label, nullptr);
  const auto& chart = std::get<BarChart>(by_label->plot);
  EXPECT_EQ(chart.categories, (std::vector<std::string>{"clean", "occlusion"}));
  ASSERT_EQ(chart.groups.size(), 2u);
  EXPECT_DOUBLE_EQ(chart.groups[0].values[1], 0.2);  // visual kept less under occlusion
  EXPECT_DOUBLE_EQ(chart.groups[1].values[1], 0.8);
  EXPECT_EQ(speed_figures, 2u);  // angular and linear speed, from the clean run
}

}  // namespace
}  // namespace ssf::report
