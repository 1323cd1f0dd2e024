// Mask analysis (paper Fig. 4 / 5) on a hand-made six-pair sequence (data/masks/):
// per pair k (frames k-1 -> k, 0.1 s apart) the ground truth turns by a_k about z and moves
// d_k along the body's heading:
//   a_k [deg] = 1, 2, 5.5, 9, 3, 0    -> angular speed 10, 20, 55, 90, 30, 0 deg/s
//   d_k [m]   = 0.1, 0.5, 0.2, 0.9, 0.35, 0.05 -> linear speed 1, 5, 2, 9, 3.5, 0.5 m/s
//   visual    = 0.9, 0.8, 0.3, 0.6, 0.5, 1.0
//   inertial  = 0.2, 0.4, 0.7, nan, 0.5, 0.1
// labels: frame 2 occlusion, frame 4 blur_noise|missing_imu, frame 6 occlusion, others none.
// Every expected number below is worked out by hand from these.
#include <cmath>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "ssf/datasets/trajectory.h"
#include "ssf/core/input_error.h"
#include "ssf/evaluation/mask_analysis.h"
#include "ssf/evaluation/relative_pose_csv.h"
#include "ssf/core/so3.h"
#include "test_data.h"

namespace ssf::evaluation {
namespace {

const std::filesystem::path kData = std::filesystem::path(SSF_SOURCE_DIR) / "tests/evaluation/data/masks";
constexpr TimestampNs kT0 = 1403715273000000000;
constexpr TimestampNs kDt = 100000000;

FrameLabel label(std::size_t k, std::vector<DegradationKind> kinds) {
  FrameLabel l;
  l.t_ns = kT0 + static_cast<TimestampNs>(k) * kDt;
  l.frame_index = k;
  for (DegradationKind kind : kinds) l.applied.push_back({kind, {}});
  return l;
}

std::vector<FrameLabel> fixtureLabels() {
  using K = DegradationKind;
  return {label(0, {}), label(1, {}), label(2, {K::kOcclusion}), label(3, {}),
          label(4, {K::kBlurNoise, K::kMissingImu}), label(5, {}), label(6, {K::kOcclusion})};
}

Trajectory fixtureGroundTruth() {
  return readTrajectory(kData / "gt.csv", TrajectoryFormat::kEurocCsv);
}

const LabelSelection& group(const MaskAnalysis& a, const std::string& name) {
  for (const auto& g : a.by_label) {
    if (g.group == name) return g;
  }
  throw std::runtime_error("no group " + name);
}

TEST(RelativePoseCsv, ReadsHeaderValuesAndNan) {
  const auto ms = readRelativePoseCsv(kData / "measurements.csv");
  ASSERT_EQ(ms.size(), 6u);
  EXPECT_EQ(ms[3].t_prev_ns, kT0 + 3 * kDt);
  EXPECT_EQ(ms[3].t_curr_ns, kT0 + 4 * kDt);
  EXPECT_EQ(ms[3].index, 4u);
  EXPECT_DOUBLE_EQ(ms[3].visual_selection, 0.6);
  EXPECT_TRUE(std::isnan(ms[3].inertial_selection));
  EXPECT_TRUE(ms[3].imu_missing);
  EXPECT_FALSE(ms[3].image_missing);
  EXPECT_NEAR(ms[3].T_prev_curr.translation().x(), 0.890114277, 1e-12);
  EXPECT_NEAR(so3::log(ms[3].T_prev_curr.rotation()).z(), 0.157079633, 1e-9);
  EXPECT_DOUBLE_EQ(ms[3].variance[3], 0.0001);
  EXPECT_DOUBLE_EQ(ms[3].inference_ms, 13.5);
}

TEST(RelativePoseCsv, RoundTripsToCsvRow) {
  RelativePoseMeasurement m;
  m.t_prev_ns = 10;
  m.t_curr_ns = 20;
  m.index = 7;
  m.T_prev_curr = SE3(so3::expQuat(Eigen::Vector3d(0.01, -0.02, 0.3)), Eigen::Vector3d(1.5, -2.0, 0.25));
  m.visual_selection = 0.25;
  m.image_missing = true;
  const std::filesystem::path path = test::makeTempDir("relative_pose_csv") / "m.csv";
  std::ofstream(path) << relativePoseCsvHeader() << "\n" << toCsvRow(m) << "\n";
  const auto back = readRelativePoseCsv(path);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].index, 7u);
  EXPECT_NEAR((back[0].T_prev_curr.translation() - m.T_prev_curr.translation()).norm(), 0.0, 1e-8);
  EXPECT_NEAR(back[0].T_prev_curr.rotation().angularDistance(m.T_prev_curr.rotation()), 0.0, 1e-8);
  EXPECT_DOUBLE_EQ(back[0].visual_selection, 0.25);
  EXPECT_TRUE(std::isnan(back[0].inertial_selection));  // the default: vision-only has none
  EXPECT_TRUE(back[0].image_missing);
}

struct BadRow {
  std::string row;
  std::string field;
};

TEST(RelativePoseCsv, BadRowsNameLineAndField) {
  const std::string good = "1,2,1,0,0,0,0,0,0,1,1,1,1,1,1,0.5,0.5,0,0,1";
  const std::vector<BadRow> cases = {
      {"1,2,1,0,0,0,0,0,0,1,1,1,1,1,1,1.5,0.5,0,0,1", "visual_selection"},
      {"1,2,1,0,0,0,0,0,0,1,1,1,1,1,1,0.5,-0.1,0,0,1", "inertial_selection"},
      {"1,2,1,0,0,0,0,0,0,1,1,1,1,1,1,0.5,0.5,2,0,1", "image_missing"},
      {"1,2,1,0,0,0,0,0,0,1,1,1,1,1,1,0.5,0.5,0,x,1", "imu_missing"},
      {"5,5,1,0,0,0,0,0,0,1,1,1,1,1,1,0.5,0.5,0,0,1", "t_curr_ns"},
      {"1,2,1,nan,0,0,0,0,0,1,1,1,1,1,1,0.5,0.5,0,0,1", "tx"},
      {"1,2,1,0,0,0,0,0,0,1,1,1,1,1,1,0.5,0.5,0,0", "inference_ms"},
      {"1,2,-1,0,0,0,0,0,0,1,1,1,1,1,1,0.5,0.5,0,0,1", "index"},
      {"1,2,1,0,0,0,0,0,0,1,-1,1,1,1,1,0.5,0.5,0,0,1", "var_ty"},
  };
  const std::filesystem::path dir = test::makeTempDir("relative_pose_csv_bad");
  for (const BadRow& c : cases) {
    const std::filesystem::path path = dir / "bad.csv";
    std::ofstream(path) << relativePoseCsvHeader() << "\n" << good << "\n" << c.row << "\n";
    try {
      readRelativePoseCsv(path);
      ADD_FAILURE() << "accepted: " << c.row;
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), 3) << c.row;
      EXPECT_EQ(e.field(), c.field) << c.row << ": " << e.what();
      EXPECT_EQ(e.file(), path.string());
    }
  }
}

TEST(MaskAnalysis, SelectionPerLabelMatchesHandComputedMeans) {
  const MaskAnalysis a = analyzeMasks(readRelativePoseCsv(kData / "measurements.csv"), fixtureLabels(),
                                      fixtureGroundTruth());
  ASSERT_EQ(a.by_label.size(), 5u);
  const std::vector<std::string> order = {"all", "clean", "occlusion", "blur_noise", "missing_imu"};
  for (std::size_t i = 0; i < order.size(); ++i) EXPECT_EQ(a.by_label[i].group, order[i]);

  const auto& all = group(a, "all").rates;
  EXPECT_EQ(all.pairs, 6u);
  EXPECT_NEAR(all.visual_mean, 4.1 / 6.0, 1e-12);
  EXPECT_EQ(all.inertial_count, 5u);
  EXPECT_NEAR(all.inertial_mean, 1.9 / 5.0, 1e-12);
  const auto& clean = group(a, "clean").rates;  // pairs 1, 3, 5
  EXPECT_EQ(clean.pairs, 3u);
  EXPECT_NEAR(clean.visual_mean, 1.7 / 3.0, 1e-12);
  EXPECT_NEAR(clean.inertial_mean, 1.4 / 3.0, 1e-12);
  const auto& occlusion = group(a, "occlusion").rates;  // pairs 2, 6
  EXPECT_EQ(occlusion.pairs, 2u);
  EXPECT_NEAR(occlusion.visual_mean, 0.9, 1e-12);
  EXPECT_NEAR(occlusion.inertial_mean, 0.25, 1e-12);
  for (const char* name : {"blur_noise", "missing_imu"}) {  // pair 4 only, no inertial rate
    const auto& r = group(a, name).rates;
    EXPECT_EQ(r.pairs, 1u);
    EXPECT_NEAR(r.visual_mean, 0.6, 1e-12);
    EXPECT_EQ(r.inertial_count, 0u);
    EXPECT_TRUE(std::isnan(r.inertial_mean));
  }
}

TEST(MaskAnalysis, GroundTruthSpeedsPerPair) {
  const auto ms = readRelativePoseCsv(kData / "measurements.csv");
  const auto motions = pairMotions(fixtureGroundTruth(), ms, {});
  const std::vector<double> angular = {10, 20, 55, 90, 30, 0};
  const std::vector<double> linear = {1, 5, 2, 9, 3.5, 0.5};
  ASSERT_EQ(motions.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(motions[i].angular_speed_deg_s, angular[i], 1e-6) << i;
    EXPECT_NEAR(motions[i].linear_speed_m_s, linear[i], 1e-9) << i;
  }
}

TEST(MaskAnalysis, AngularSpeedBinsOfFixedWidth) {
  MaskAnalysisOptions options;
  options.angular.bin_width = 25.0;  // max 90 -> 4 bins up to 100
  const MaskAnalysis a =
      analyzeMasks(readRelativePoseCsv(kData / "measurements.csv"), {}, fixtureGroundTruth(), options);
  ASSERT_EQ(a.by_angular_speed.size(), 4u);
  EXPECT_DOUBLE_EQ(a.by_angular_speed[3].lower, 75.0);
  EXPECT_DOUBLE_EQ(a.by_angular_speed[3].upper, 100.0);
  const auto& b0 = a.by_angular_speed[0].rates;  // 10, 20, 0 deg/s: pairs 1, 2, 6
  EXPECT_EQ(b0.pairs, 3u);
  EXPECT_NEAR(b0.visual_mean, 0.9, 1e-12);
  EXPECT_NEAR(b0.inertial_mean, 0.7 / 3.0, 1e-12);
  const auto& b1 = a.by_angular_speed[1].rates;  // 30: pair 5
  EXPECT_EQ(b1.pairs, 1u);
  EXPECT_NEAR(b1.visual_mean, 0.5, 1e-12);
  const auto& b2 = a.by_angular_speed[2].rates;  // 55: pair 3
  EXPECT_NEAR(b2.visual_mean, 0.3, 1e-12);
  EXPECT_NEAR(b2.inertial_mean, 0.7, 1e-12);
  const auto& b3 = a.by_angular_speed[3].rates;  // 90: pair 4
  EXPECT_NEAR(b3.visual_mean, 0.6, 1e-12);
  EXPECT_TRUE(std::isnan(b3.inertial_mean));
  // Without labels only "all" is reported.
  ASSERT_EQ(a.by_label.size(), 1u);
  EXPECT_EQ(a.by_label[0].group, "all");
}

TEST(MaskAnalysis, LinearSpeedBinsOverTheObservedRange) {
  MaskAnalysisOptions options;
  options.linear.bin_count = 3;  // max 9 m/s -> [0,3) [3,6) [6,9]
  const MaskAnalysis a =
      analyzeMasks(readRelativePoseCsv(kData / "measurements.csv"), {}, fixtureGroundTruth(), options);
  ASSERT_EQ(a.by_linear_speed.size(), 3u);
  EXPECT_NEAR(a.by_linear_speed[2].upper, 9.0, 1e-9);
  const auto& b0 = a.by_linear_speed[0].rates;  // 1, 2, 0.5: pairs 1, 3, 6
  EXPECT_EQ(b0.pairs, 3u);
  EXPECT_NEAR(b0.visual_mean, 2.2 / 3.0, 1e-12);
  EXPECT_NEAR(b0.inertial_mean, 1.0 / 3.0, 1e-12);
  const auto& b1 = a.by_linear_speed[1].rates;  // 5, 3.5: pairs 2, 5
  EXPECT_EQ(b1.pairs, 2u);
  EXPECT_NEAR(b1.visual_mean, 0.65, 1e-12);
  EXPECT_NEAR(b1.inertial_mean, 0.45, 1e-12);
  const auto& b2 = a.by_linear_speed[2].rates;  // 9 (the maximum, on the closed last edge): pair 4
  EXPECT_EQ(b2.pairs, 1u);
  EXPECT_NEAR(b2.visual_mean, 0.6, 1e-12);
}

TEST(MaskAnalysis, PairAcrossASkippedFrameCarriesItsLabel) {
  auto ms = readRelativePoseCsv(kData / "measurements.csv");
  // Frame 4 dropped by the consumer: one pair 3 -> 5 spans it.
  RelativePoseMeasurement across = ms[3];
  across.t_curr_ns = ms[4].t_curr_ns;
  const auto masks = pairDegradationMasks(fixtureLabels(), {across, ms[4]}, 1000);
  const DegradationMask blur_imu = (1u << static_cast<unsigned>(DegradationKind::kBlurNoise)) |
                                   (1u << static_cast<unsigned>(DegradationKind::kMissingImu));
  EXPECT_EQ(masks[0], blur_imu);
  EXPECT_EQ(masks[1], 0u);  // pair 4 -> 5: frame 5 is clean
  // A stamp 2 ms away from every label is not matched at a 1 ms tolerance.
  RelativePoseMeasurement off = ms[0];
  off.t_curr_ns += 2'000'000;
  EXPECT_EQ(pairDegradationMasks(fixtureLabels(), {off}, 1'000'000)[0], kUnlabelled);
}

TEST(MaskAnalysis, PairsOutsideTheGroundTruthAreCountedNotBinned) {
  auto ms = readRelativePoseCsv(kData / "measurements.csv");
  RelativePoseMeasurement late = ms[5];
  late.t_prev_ns += 10 * kDt;
  late.t_curr_ns += 10 * kDt;
  ms.push_back(late);
  MaskAnalysisOptions options;
  options.angular.bin_width = 25.0;
  const MaskAnalysis a = analyzeMasks(ms, {}, fixtureGroundTruth(), options);
  EXPECT_EQ(a.pairs_without_ground_truth, 1u);
  EXPECT_TRUE(std::isnan(a.motions[6].linear_speed_m_s));
  std::size_t binned = 0;
  for (const auto& b : a.by_angular_speed) binned += b.rates.pairs;
  EXPECT_EQ(binned, 6u);
  EXPECT_EQ(a.by_label[0].rates.pairs, 7u);
}

TEST(MaskAnalysis, WritesCsvFiles) {
  const MaskAnalysis a = analyzeMasks(readRelativePoseCsv(kData / "measurements.csv"), fixtureLabels(),
                                      fixtureGroundTruth());
  const std::filesystem::path dir = test::makeTempDir("mask_analysis_csv") / "out";
  writeMaskAnalysisCsv(a, dir);
  std::ifstream in(dir / "selection_by_label.csv");
  std::string header, all, clean, occlusion, blur;
  std::getline(in, header);
  std::getline(in, all);
  std::getline(in, clean);
  std::getline(in, occlusion);
  std::getline(in, blur);
  EXPECT_EQ(header, "group,pairs,visual_count,visual_selection,inertial_count,inertial_selection");
  EXPECT_EQ(occlusion, "occlusion,2,2,0.9,2,0.25");
  EXPECT_EQ(blur, "blur_noise,1,1,0.6,0,nan");
  std::ifstream pairs(dir / "pairs.csv");
  std::string line;
  for (int i = 0; i < 5; ++i) std::getline(pairs, line);  // header + pairs 1..4
  EXPECT_EQ(line.substr(0, line.find(',', line.find(',', line.find(',') + 1) + 1)),
            "1403715273300000000,1403715273400000000,4");
  EXPECT_NE(line.find(",blur_noise|missing_imu,0.6,nan,0,1"), std::string::npos) << line;
  EXPECT_TRUE(std::filesystem::exists(dir / "selection_by_angular_speed.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "selection_by_linear_speed.csv"));
}

TEST(MaskAnalysis, RejectsBadBinning) {
  const auto ms = readRelativePoseCsv(kData / "measurements.csv");
  EXPECT_THROW(selectionBySpeed(ms, std::vector<double>(ms.size(), 1.0), {0, 0.0}), std::invalid_argument);
  EXPECT_THROW(selectionBySpeed(ms, std::vector<double>(ms.size(), 1.0), {3, -1.0}), std::invalid_argument);
  EXPECT_THROW(selectionBySpeed(ms, std::vector<double>(2, 1.0), {3, 0.0}), std::invalid_argument);
}

}  // namespace
}  // namespace ssf::evaluation
