// Builds the standard evaluation report of a synthetic drifting car trajectory with
// degradation labels: two "estimators" against one ground truth. Writes into a temp
// folder, or into $SSF_EXAMPLE_REPORT_DIR when set (to look at the figures).
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "ssf/evaluation/evaluate.h"
#include "ssf/report/evaluation_report.h"
#include "ssf/report/writer.h"
#include "test_data.h"

namespace ssf::report {
namespace {

constexpr TimestampNs kPeriod = 100'000'000;  // 10 Hz like KITTI

/// A 2-D car path: straight, a long left curve, straight, a right curve (about 1.3 km).
Trajectory carGroundTruth() {
  Trajectory gt;
  double x = 0.0, y = 0.0, yaw = 0.0;
  const double speed = 10.0;  // m/s
  for (int k = 0; k < 1300; ++k) {
    const double t = 0.1 * k;
    double yaw_rate = 0.0;
    if (t > 20 && t < 50) yaw_rate = 0.06;
    if (t > 80 && t < 100) yaw_rate = -0.09;
    gt.push_back({static_cast<TimestampNs>(k) * kPeriod,
                  SE3(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix(), Eigen::Vector3d(x, y, 0))});
    x += speed * 0.1 * std::cos(yaw);
    y += speed * 0.1 * std::sin(yaw);
    yaw += yaw_rate * 0.1;
  }
  return gt;
}

/// Integrates the ground truth's relative motions with a scale error, a yaw-rate bias and
/// per-frame noise that is larger on degraded frames.
Trajectory driftingEstimate(const Trajectory& gt, const std::vector<FrameLabel>& labels, double scale,
                            double yaw_bias_rad, double noise_m, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  Trajectory est = {{gt[0].t_ns, gt[0].T_W_B}};
  for (std::size_t k = 1; k < gt.size(); ++k) {
    const SE3 delta = gt[k - 1].T_W_B.inverse() * gt[k].T_W_B;
    const double boost = labels[k].applied.empty() ? 1.0 : 6.0;
    const Eigen::Vector3d t = scale * delta.translation() + boost * noise_m * Eigen::Vector3d(n(rng), n(rng), 0.0);
    const Eigen::Quaterniond q =
        delta.rotation() * Eigen::Quaterniond(Eigen::AngleAxisd(yaw_bias_rad + boost * 1e-4 * n(rng), Eigen::Vector3d::UnitZ()));
    est.push_back({gt[k].t_ns, est.back().T_W_B * SE3(q, t)});
  }
  return est;
}

std::vector<FrameLabel> labelsFor(const Trajectory& gt) {
  std::vector<FrameLabel> labels;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::size_t k = 0; k < gt.size(); ++k) {
    FrameLabel l;
    l.t_ns = gt[k].t_ns;
    l.frame_index = k;
    const double r = u(rng);
    if (k > 0 && r < 0.1) l.applied.push_back({DegradationKind::kOcclusion, {{"size", 64}}});
    else if (k > 0 && r < 0.2) l.applied.push_back({DegradationKind::kBlurNoise, {{"sigma", 15}}});
    else if (k > 0 && r < 0.3) l.applied.push_back({DegradationKind::kMissingImage, {}});
    labels.push_back(l);
  }
  return labels;
}

TEST(EvaluationReport, ExampleReportOfADriftingCar) {
  const Trajectory gt = carGroundTruth();
  const std::vector<FrameLabel> labels = labelsFor(gt);
  evaluation::EvaluationOptions options;
  options.alignment = evaluation::AlignmentMethod::kSe3;
  options.rpe.deltas_m = {10.0, 100.0};
  std::vector<EvaluatedRun> runs;
  runs.push_back({"fusion (1 % scale)", evaluation::evaluate(gt, driftingEstimate(gt, labels, 1.01, 2e-5, 0.01, 1), options, labels)});
  runs.push_back({"vision only (yaw drift)", evaluation::evaluate(gt, driftingEstimate(gt, labels, 1.0, 2e-4, 0.03, 2), options, labels)});

  // The drifting estimate is worse on every headline number.
  EXPECT_GT(runs[1].result.find("ate")->translation_stats.rmse, runs[0].result.find("ate")->translation_stats.rmse);
  EXPECT_GT(runs[1].result.kitti.r_rel_deg_per_100m, runs[0].result.kitti.r_rel_deg_per_100m);
  // Degraded frames carry 6x the noise: their per-frame error is larger than the clean ones'.
  const auto& split = runs[0].result.find("frame_to_frame")->translation_by_label;
  EXPECT_GT(split.at("occlusion").mean, 3.0 * split.at("clean").mean);

  const Document doc = buildEvaluationReport(runs, {"Example: synthetic drifting car", {"Synthetic, seeded."}});
  const char* env = std::getenv("SSF_EXAMPLE_REPORT_DIR");
  const std::filesystem::path dir = env != nullptr ? std::filesystem::path(env) : test::makeTempDir("example_report");
  const WrittenReport written = writeReport(doc, dir);
  EXPECT_TRUE(std::filesystem::exists(dir / "tables" / "summary.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "tables" / "by_degradation.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "figures" / "top_view.csv"));
  if (GnuplotRenderer().available()) {
    EXPECT_EQ(written.figures.size(), 6u);  // top view, 2 over distance, KITTI bars, 2 degradation bars
    EXPECT_TRUE(written.plot_problems.empty()) << written.plot_problems.front();
  }
}

}  // namespace
}  // namespace ssf::report
