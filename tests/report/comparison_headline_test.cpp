// The comparison report's headline, robustness curves, fixed estimator styles, robust
// axis limits and speed table, from hand-made results with hand-computed answers.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "../../report/src/axis_limits.h"
#include "ssf/report/comparison_report.h"
#include "ssf/report/comparison_speed.h"
#include "ssf/report/estimator_style.h"

namespace ssf::report {
namespace {

ComparisonRun run(std::size_t d, std::size_t c, std::size_t e, std::uint64_t seed, double t, std::size_t resets = 0) {
  ComparisonRun x;
  x.dataset = d;
  x.condition = c;
  x.estimator = e;
  x.seed = seed;
  x.ok = true;
  x.t_mae_m = t;
  x.r_mae_deg = 10 * t;
  x.ate_rmse_m = 20 * t;
  x.pose_coverage = 1.0;
  x.resets = resets;
  return x;
}

ComparisonRun failed(std::size_t d, std::size_t c, std::size_t e, std::uint64_t seed) {
  ComparisonRun x = run(d, c, e, seed, 0.0);
  x.ok = false;
  x.reason = "diverged";
  return x;
}

// car: normal (clean) and all (2 seeds); estimators msckf, optimizer-classical (classical),
// neural-soft (learned), hybrid-hard (hybrid).
ComparisonInput threeFamilies() {
  ComparisonInput in;
  in.datasets = {{"car", "car", "simulated car"}};
  in.conditions = {{"normal", "clean", true, false}, {"all", "all seven", false, false}};
  in.estimators = {{"msckf", "classical", "msckf"},
                   {"optimizer-classical", "classical", "optimizer-classical"},
                   {"neural-soft", "learned", "neural-soft"},
                   {"hybrid-hard", "hybrid", "hybrid-hard"}};
  in.runs = {run(0, 0, 0, 1, 0.020), run(0, 0, 1, 1, 0.030, 2), run(0, 0, 2, 1, 0.100), run(0, 0, 3, 1, 0.025),
             // under all: msckf fails one seed (so optimizer-classical, 0.08, is the classical best
             // despite msckf's lower 0.04), hybrid-hard leads with mean(0.05, 0.07) = 0.06.
             run(0, 1, 0, 1, 0.040), failed(0, 1, 0, 2), run(0, 1, 1, 1, 0.070, 1), run(0, 1, 1, 2, 0.090),
             run(0, 1, 2, 1, 0.200), run(0, 1, 2, 2, 0.220), run(0, 1, 3, 1, 0.050), run(0, 1, 3, 2, 0.070)};
  return in;
}

const Section* findSection(const Document& doc, const std::string& heading) {
  for (const Section& s : doc.sections) {
    if (s.heading.rfind(heading, 0) == 0) return &s;
  }
  return nullptr;
}

TEST(ComparisonHeadline, BestOfEachFamilyPrefersFewerFailuresThenLowerError) {
  const Document doc = buildComparisonReport(threeFamilies());
  ASSERT_FALSE(doc.sections.empty());
  EXPECT_EQ(doc.sections.front().heading, "Headline");
  const Table& t = doc.sections.front().tables.at(0);
  EXPECT_EQ(t.id, "headline");
  ASSERT_EQ(t.rows.size(), 2u);
  // Columns: dataset, condition, then (best, t, Fail, resets) for classical, learned, hybrid.
  ASSERT_EQ(t.columns.size(), 14u);
  EXPECT_EQ(t.rows[0][2].text, "msckf");
  EXPECT_DOUBLE_EQ(*t.rows[0][3].number, 0.020);
  EXPECT_EQ(t.rows[1][2].text, "optimizer-classical");  // msckf failed a seed under all
  EXPECT_DOUBLE_EQ(*t.rows[1][3].number, 0.080);
  EXPECT_EQ(t.rows[1][4].text, "0/2");
  EXPECT_DOUBLE_EQ(*t.rows[1][5].number, 1.0);            // its resets over both seeds
  EXPECT_EQ(t.rows[1][10].text, "hybrid-hard");
  EXPECT_DOUBLE_EQ(*t.rows[1][11].number, 0.060);
}

TEST(ComparisonHeadline, SentenceComparesFamiliesAndNamesFailuresAndResets) {
  const Document doc = buildComparisonReport(threeFamilies());
  ASSERT_EQ(doc.sections.front().paragraphs.size(), 1u);
  const std::string& text = doc.sections.front().paragraphs.front();
  // normal: msckf 0.02 vs neural-soft 0.1 (5x) and hybrid-hard 0.025 (20 % lower).
  EXPECT_NE(text.find("car: Under normal, msckf (classical) leads with 0.02 m, 5× lower than the best learned "
                      "(neural-soft, 0.1 m) and 20 % lower than the best hybrid (hybrid-hard, 0.025 m)"),
            std::string::npos)
      << text;
  // all: hybrid-hard 0.06 vs optimizer-classical 0.08 -> 25 % lower; vs neural-soft 0.21 -> 3.5x.
  EXPECT_NE(text.find("under all, hybrid-hard (hybrid) leads with 0.06 m, 25 % lower than the best classical "
                      "(optimizer-classical, 0.08 m) and 3.5× lower than the best learned (neural-soft, 0.21 m)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("Failed: msckf on 1 of 2 seeds under all."), std::string::npos) << text;
  EXPECT_NE(text.find("Re-initialized: optimizer-classical 2 times under normal; optimizer-classical 1 time under all."),
            std::string::npos)
      << text;
  EXPECT_EQ(doc.data["headline"]["rows"].size(), 2u);
}

TEST(ComparisonHeadline, ADegradedRunIsMarkedEverywhereAndListed) {
  ComparisonInput in = threeFamilies();
  in.runs[1].reset_reasons = "visual-inertial divergence";  // optimizer-classical, normal: 2 resets
  const Document doc = buildComparisonReport(in);
  bool marked = false, listed = false;
  for (const Section& s : doc.sections) {
    for (const Table& t : s.tables) {
      if (t.id == "table2_car") marked = t.rows[1][1].text == "0.0300 (2 resets)";
      if (t.id == "degraded") {
        ASSERT_EQ(t.rows.size(), 2u);  // normal (2 resets) and all seed 1 (1 reset)
        listed = t.rows[0][2].text == "optimizer-classical" && t.rows[0][5].text == "visual-inertial divergence";
      }
    }
  }
  EXPECT_TRUE(marked);
  EXPECT_TRUE(listed);
  EXPECT_EQ(doc.data["runs"][1]["status"], "degraded");
  EXPECT_EQ(doc.data["runs"][0]["status"], "ok");
}

ComparisonInput withSweep() {
  ComparisonInput in = threeFamilies();
  // Sweep "occ" at 0 (clean), 0.2 and 0.5; msckf fails every seed at 0.5.
  const std::size_t base = in.conditions.size();
  for (double rate : {0.0, 0.2, 0.5}) {
    ComparisonCondition c{"occ@" + std::to_string(rate), "sweep point", rate == 0.0, rate > 0.0, "occ", rate,
                          "event rate of occlusion"};
    in.conditions.push_back(c);
  }
  for (std::size_t e = 0; e < in.estimators.size(); ++e) {
    in.runs.push_back(run(0, base, e, 1, 0.01 * (e + 1)));
    for (std::uint64_t seed : {1, 2}) {
      in.runs.push_back(run(0, base + 1, e, seed, 0.02 * (e + 1) * seed));
      in.runs.push_back(e == 0 ? failed(0, base + 2, e, seed) : run(0, base + 2, e, seed, 0.04 * (e + 1)));
    }
  }
  return in;
}

TEST(ComparisonSweep, TablesAndFiguresFollowIntensityAndStayOutOfTheOtherTables) {
  const Document doc = buildComparisonReport(withSweep());
  const Section* curves = findSection(doc, "Robustness curves");
  ASSERT_NE(curves, nullptr);
  ASSERT_EQ(curves->tables.size(), 1u);
  const Table& t = curves->tables.front();
  EXPECT_EQ(t.id, "sweep_occ_car");
  ASSERT_EQ(t.column_groups.size(), 4u);
  EXPECT_EQ(t.column_groups[2].label, "0.2");
  // msckf: clean 0.01; 0.2 -> mean(0.02, 0.04) = 0.03; 0.5 -> Fail, share 1.
  EXPECT_DOUBLE_EQ(*t.rows[0][2].number, 0.01);
  EXPECT_DOUBLE_EQ(*t.rows[0][4].number, 0.03);
  EXPECT_EQ(t.rows[0][6].text, "Fail");
  EXPECT_DOUBLE_EQ(*t.rows[0][7].number, 1.0);
  EXPECT_DOUBLE_EQ(*t.rows[1][7].number, 0.0);

  ASSERT_EQ(curves->figures.size(), 1u);
  const auto& plot = std::get<PanelPlot>(curves->figures.front().plot);
  ASSERT_EQ(plot.panels.size(), 6u);  // error and Fail share for three families
  EXPECT_EQ(plot.columns, 3u);
  const Series& msckf_error = plot.panels[0].series.at(0);
  EXPECT_EQ(msckf_error.x, (std::vector<double>{0.0, 0.2, 0.5}));
  EXPECT_TRUE(std::isnan(msckf_error.y[2]));  // a gap where every seed failed
  EXPECT_EQ(plot.panels[3].series.at(0).y, (std::vector<double>{0.0, 0.0, 1.0}));

  // Sweep points are not columns of Tables 2-4 nor rows of the headline.
  for (const Section& s : doc.sections) {
    for (const Table& table : s.tables) {
      if (table.id == "table2_car") {
        EXPECT_EQ(table.columns.size(), 1u + 3u * 2u);
      }
      if (table.id == "headline") {
        EXPECT_EQ(table.rows.size(), 2u);
      }
    }
  }
}

TEST(EstimatorStyle, TwelveRegisteredEstimatorsGetFixedDistinctStyles) {
  const std::vector<std::string> names = {"msckf",         "imu-dead-reckoning", "optimizer-classical", "msckf-learned",
                                          "neural-vo",     "neural-direct",      "neural-soft",         "neural-hard",
                                          "hybrid-direct", "hybrid-soft",        "hybrid-hard",         "optimizer-full"};
  const std::vector<LineStyle> styles = estimatorStyles(names);
  std::set<std::string> colors;
  for (const LineStyle& s : styles) {
    colors.insert(s.color);
    EXPECT_NE(s.color, referenceStyle().color);
  }
  EXPECT_EQ(colors.size(), 12u);
  // The same estimator keeps its style in another report with other neighbours.
  const std::vector<LineStyle> other = estimatorStyles({"neural-soft", "msckf"});
  EXPECT_EQ(other[0].color, styles[6].color);
  EXPECT_EQ(other[1].color, styles[0].color);
  // Families differ in dash pattern.
  EXPECT_NE(styles[0].dash_type, styles[4].dash_type);
  EXPECT_NE(styles[4].dash_type, styles[9].dash_type);
}

TEST(EstimatorStyle, ASecondConfigurationOfTheSameEstimatorLooksDifferent) {
  const std::vector<LineStyle> styles = estimatorStyles({"hybrid-soft", "hybrid-soft", "", "custom"});
  for (std::size_t i = 0; i < styles.size(); ++i) {
    for (std::size_t j = i + 1; j < styles.size(); ++j) {
      EXPECT_FALSE(styles[i].color == styles[j].color && styles[i].dash_type == styles[j].dash_type &&
                   styles[i].point_type == styles[j].point_type)
          << i << " and " << j;
    }
  }
}

TEST(AxisLimits, ErrorAxisClipsOnlyWhenASpikeDominates) {
  std::vector<double> values;
  for (int i = 1; i <= 100; ++i) values.push_back(0.01 * i);  // 0.01 .. 1.00
  const comparison::ErrorAxis plain = comparison::errorAxis(values);
  EXPECT_EQ(plain.clipped, 0u);
  EXPECT_DOUBLE_EQ(plain.top, 1.05);
  EXPECT_EQ(plain.note("m"), "");
  values.push_back(50.0);  // one spike
  const comparison::ErrorAxis clipped = comparison::errorAxis(values);
  // 99th percentile of 101 values: index 99 of the sorted list = 1.00.
  EXPECT_NEAR(clipped.top, 1.05 * 1.0, 1e-12);
  EXPECT_EQ(clipped.clipped, 1u);
  EXPECT_NE(clipped.note("m").find("1 of 101 points lie above it, up to 50 m"), std::string::npos);
  EXPECT_DOUBLE_EQ(comparison::quantile({3.0, 1.0, 2.0, std::nan("")}, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(comparison::quantile({0.0, 10.0}, 0.25), 2.5);
}

TEST(AxisLimits, TopViewHoldsTheReferenceAndNamesEstimatesThatLeave) {
  LinePlot panel;
  Series good;
  good.name = "good";
  good.x = {0, 1, 2, 3};
  good.y = {0, 0, 1, 1};
  Series wild;
  wild.name = "wild";
  for (int i = 0; i < 100; ++i) {
    wild.x.push_back(i < 99 ? 0.01 * i : 1000.0);  // one point far away
    wild.y.push_back(0.0);
  }
  Series gt = good;
  gt.name = "ground truth";
  panel.series = {good, wild, gt};
  std::vector<LinePlot> panels = {panel};
  const std::vector<std::string> leaving = comparison::fitTopView(panels);
  EXPECT_EQ(leaving, (std::vector<std::string>{"wild"}));
  ASSERT_TRUE(panels[0].x_range.has_value());
  EXPECT_LE(panels[0].x_range->first, 0.0);
  EXPECT_GE(panels[0].x_range->second, 3.0);
  EXPECT_LT(panels[0].x_range->second, 10.0);  // the far point does not set the axis
}

TEST(ComparisonSpeed, MediansPerEstimatorFromWallTimesAndStages) {
  const ComparisonInput in = threeFamilies();
  // msckf runs 0 and 4 (and 5): 100 frames in 1 s, 2 s and 4 s -> 100, 50, 25 frames/s.
  std::vector<RunTiming> timings = {{0, 1.0, 100, {{"frontend", 1.0}}, false},
                                    {4, 2.0, 100, {{"frontend", 3.0}}, false},
                                    {5, 4.0, 100, {{"frontend", 2.0}, {"filter", 0.5}}, true}};
  const Section s = speedSection(in, timings, 2);
  const Table& t = s.tables.at(0);
  ASSERT_EQ(t.rows.size(), 1u);  // the other estimators have no timings
  EXPECT_EQ(t.rows[0][0].text, "msckf");
  EXPECT_EQ(t.rows[0][2].text, "3");
  EXPECT_DOUBLE_EQ(*t.rows[0][3].number, 50.0);
  EXPECT_DOUBLE_EQ(*t.rows[0][4].number, 25.0);
  EXPECT_DOUBLE_EQ(*t.rows[0][5].number, 100.0);
  // stages sorted by name: filter, frontend.
  EXPECT_EQ(t.columns[6], "filter");
  EXPECT_DOUBLE_EQ(*t.rows[0][6].number, 0.5);
  EXPECT_DOUBLE_EQ(*t.rows[0][7].number, 2.0);
}

}  // namespace
}  // namespace ssf::report
