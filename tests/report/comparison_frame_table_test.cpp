// The per-frame relative pose error table of the comparison report from hand-made
// results: estimators then baselines, seeds averaged, winners marked, rotation-only
// baselines without t, failed-only rows flagged and never winners, the sentence saying
// which baseline beats which estimator, and the two checks of the paper's claims.
#include <gtest/gtest.h>

#include <cmath>

#include "ssf/report/comparison_report.h"

namespace ssf::report {
namespace {

evaluation::FrameRelativeErrorSummary summary(double t_mean, double r_mean, std::size_t missing = 0) {
  evaluation::FrameRelativeErrorSummary s;
  s.pairs = 100;
  s.missing_translation = s.missing_rotation = missing;
  s.translation_m.count = s.rotation_deg.count = 100 - missing;
  s.translation_m.mean = t_mean;
  s.translation_m.rmse = 2.0 * t_mean;
  s.translation_m.median = 0.5 * t_mean;
  s.rotation_deg.mean = r_mean;
  s.rotation_deg.rmse = 2.0 * r_mean;
  s.rotation_deg.median = 0.5 * r_mean;
  return s;
}

ComparisonRun run(std::size_t c, std::size_t e, std::uint64_t seed, double t, double r, std::size_t missing = 0) {
  ComparisonRun x;
  x.dataset = 0;
  x.condition = c;
  x.estimator = e;
  x.seed = seed;
  x.ok = true;
  x.t_mae_m = t;
  x.r_mae_deg = r;
  x.pose_coverage = 1.0;
  x.t_rel_percent = std::nan("");  // too short for KITTI segments unless a test says otherwise
  x.frame_errors = summary(t, r, missing);
  return x;
}

ComparisonBaseline baseline(std::size_t c, std::uint64_t seed, const std::string& name, double t, double r) {
  ComparisonBaseline b;
  b.condition = c;
  b.seed = seed;
  b.name = name;
  b.errors = summary(t, r);
  if (std::isnan(t)) {  // rotation only
    b.errors.has_translation = false;
    b.errors.translation_m = {};
  }
  return b;
}

ComparisonInput sampleInput() {
  ComparisonInput in;
  in.datasets = {{"car", "car", "simulated car"}};
  in.conditions = {{"normal", "clean", true, false}, {"all", "all seven", false, false}};
  in.estimators = {{"neural-vo", "learned", "neural-vo"},
                   {"neural-soft", "learned", "neural-soft"},
                   {"imu-dead-reckoning", "classical", "imu-dead-reckoning"}};
  const double no_t = std::nan("");
  in.runs = {run(0, 0, 1, 0.05, 0.20), run(0, 1, 1, 0.03, 0.30, 4), run(0, 2, 1, 0.04, 0.10),
             run(1, 0, 1, 0.06, 0.40), run(1, 0, 2, 0.08, 0.60), run(1, 1, 1, 0.02, 0.20)};
  in.runs[0].t_rel_percent = 5.0;  // normal: neural-vo, neural-soft, dead reckoning
  in.runs[1].t_rel_percent = 3.0;
  in.runs[2].t_rel_percent = 4.0;
  ComparisonRun soft_failed;  // threw: no trajectory, no per-frame numbers
  soft_failed.condition = 1;
  soft_failed.estimator = 1;
  soft_failed.seed = 2;
  soft_failed.reason = "never initialized";
  in.runs.push_back(soft_failed);
  for (std::uint64_t seed : {1, 2}) {  // dead reckoning judged diverged, per-frame numbers kept
    ComparisonRun dr = run(1, 2, seed, 1.0, 0.5);
    dr.ok = false;
    dr.reason = "diverged: ATE RMSE 90.00 m over a 100.0 m path";
    in.runs.push_back(dr);
  }
  in.baselines = {baseline(0, 1, "constant velocity (oracle)", 0.02, 0.15), baseline(0, 1, "gyro integration", no_t, 0.05),
                  baseline(1, 1, "constant velocity (oracle)", 0.02, 0.15), baseline(1, 2, "constant velocity (oracle)", 0.02, 0.15),
                  baseline(1, 1, "gyro integration", no_t, 0.5), baseline(1, 2, "gyro integration", no_t, 0.7)};
  return in;
}

const Section* findSection(const Document& doc, const std::string& heading) {
  for (const Section& s : doc.sections) {
    if (s.heading == heading) return &s;
  }
  return nullptr;
}

const Table* findTable(const Section& s, const std::string& id) {
  for (const Table& t : s.tables) {
    if (t.id == id) return &t;
  }
  return nullptr;
}

constexpr const char* kHeading = "Per-frame relative pose error (paper metric)";

TEST(PerFrameTable, EstimatorsThenBaselinesWithWinnersMarked) {
  const Document doc = buildComparisonReport(sampleInput());
  const Section* s = findSection(doc, kHeading);
  ASSERT_NE(s, nullptr);
  const Table* t = findTable(*s, "per_frame_car_normal");
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->columns, (std::vector<std::string>{"estimator", "role", "t mean [m]", "t RMSE [m]", "r mean [deg]",
                                                  "r RMSE [deg]", "pairs", "missing", "KITTI t_rel [%]"}));
  ASSERT_EQ(t->rows.size(), 5u);
  const char* labels[] = {"neural-vo", "neural-soft", "constant velocity (oracle)", "gyro integration",
                          "imu-dead-reckoning"};
  for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(t->rows[i][0].text, labels[i]);
  EXPECT_EQ(t->rows[0][1].text, "estimator (learned)");
  EXPECT_EQ(t->rows[2][1].text, "baseline");
  EXPECT_EQ(t->rows[4][1].text, "baseline (estimator)");
  EXPECT_EQ(t->rows[0][2].text, "0.0500");
  EXPECT_EQ(t->rows[2][2].text, "0.0200 ★");  // constant velocity has the lowest t
  EXPECT_EQ(t->rows[2][3].text, "0.0400 ★");  // and t RMSE
  EXPECT_EQ(t->rows[3][2].text, "–");         // gyro integration: rotation only
  EXPECT_EQ(t->rows[3][4].text, "0.050 ★");
  ASSERT_TRUE(t->rows[3][4].number.has_value());
  EXPECT_DOUBLE_EQ(*t->rows[3][4].number, 0.05);  // CSV gets the number, not the marker
  EXPECT_EQ(t->rows[1][7].text, "4");             // missing pairs counted
  EXPECT_EQ(t->rows[1][6].text, "100");
  EXPECT_EQ(t->rows[0][8].text, "5.000");  // KITTI t_rel of the same run
  EXPECT_EQ(t->rows[3][8].text, "–");      // a baseline has no trajectory
  // Which baseline beats which estimator, on the means.
  EXPECT_NE(t->note.find("constant velocity (oracle) beats neural-vo and neural-soft on t; neural-vo and neural-soft on r."),
            std::string::npos) << t->note;
  EXPECT_NE(t->note.find("gyro integration beats neural-vo and neural-soft on r."), std::string::npos);
  EXPECT_NE(t->note.find("imu-dead-reckoning beats neural-vo on t; neural-vo and neural-soft on r."), std::string::npos);
  EXPECT_NE(t->note.find("oracle"), std::string::npos);
}

TEST(PerFrameTable, SeedsAveragedAndFailuresFlagged) {
  const Document doc = buildComparisonReport(sampleInput());
  const Table* t = findTable(*findSection(doc, kHeading), "per_frame_car_all");
  ASSERT_NE(t, nullptr);
  ASSERT_EQ(t->rows.size(), 5u);
  EXPECT_DOUBLE_EQ(*t->rows[0][2].number, 0.07);  // neural-vo: mean of seeds 1 and 2
  EXPECT_EQ(t->rows[1][2].text, "0.0200 ★ (1/2 Fail)");  // neural-soft: seed 2 failed
  EXPECT_DOUBLE_EQ(*t->rows[3][4].number, 0.6);   // gyro integration over both seeds
  EXPECT_EQ(t->rows[4][2].text, "1.0000 (Fail)");  // judged diverged: shown, never a winner
  EXPECT_EQ(t->rows[4][4].text, "0.500 (Fail)");
  EXPECT_EQ(t->rows[1][4].text, "0.200 (1/2 Fail)");  // neural-soft r, beaten by constant velocity's 0.15
  EXPECT_EQ(t->rows[2][4].text, "0.150 ★");
  // A baseline from failed runs is still compared, and says so.
  EXPECT_NE(t->note.find("imu-dead-reckoning (Fail) beats no estimator on t; no estimator on r."), std::string::npos)
      << t->note;
  EXPECT_NE(t->note.find("constant velocity (oracle) beats neural-vo on t; neural-vo and neural-soft on r."),
            std::string::npos) << t->note;
}

TEST(PerFrameTable, ChecksOfThePaperClaims) {
  const Document doc = buildComparisonReport(sampleInput());
  const Section* s = findSection(doc, kHeading);
  ASSERT_NE(s, nullptr);
  ASSERT_EQ(s->paragraphs.size(), 3u);
  // Rotation: neural-soft loses to neural-vo under normal (0.30 vs 0.20), wins under all.
  EXPECT_NE(s->paragraphs[0].find("fails in 1 of 2 — neural-soft on car/normal (r 0.300 vs 0.200 deg)"),
            std::string::npos) << s->paragraphs[0];
  // Translation: dead reckoning counts also where it was judged diverged (its per-frame
  // numbers are real); neural-vo loses under normal only.
  EXPECT_NE(s->paragraphs[1].find("fails in 1 of 4 — neural-vo on car/normal (t 0.0500 vs 0.0400 m)"),
            std::string::npos) << s->paragraphs[1];
  // KITTI t_rel only where the path had segments (normal); neural-vo loses there.
  EXPECT_NE(s->paragraphs[2].find("fails in 1 of 2 — neural-vo on car/normal (5.000 vs 4.000 %)"), std::string::npos)
      << s->paragraphs[2];
  const nlohmann::json& data = doc.data["per_frame"];
  ASSERT_EQ(data.size(), 2u);
  EXPECT_EQ(data[0]["condition"], "normal");
  EXPECT_DOUBLE_EQ(data[0]["rows"][0]["t_median_m"].get<double>(), 0.025);
  EXPECT_FALSE(data[0]["rows"][3].contains("t_mean_m"));  // gyro: no translation
  EXPECT_EQ(data[1]["rows"][4]["status"], "failed runs only");
}

TEST(PerFrameTable, AbsentWithoutPerFrameNumbers) {
  ComparisonInput in = sampleInput();
  in.baselines.clear();
  for (ComparisonRun& r : in.runs) r.frame_errors.reset();
  const Document doc = buildComparisonReport(in);
  EXPECT_EQ(findSection(doc, kHeading), nullptr);
  EXPECT_FALSE(doc.data.contains("per_frame"));
}

}  // namespace
}  // namespace ssf::report
