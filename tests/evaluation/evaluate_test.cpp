#include "ssf/evaluation/evaluate.h"

#include <gtest/gtest.h>

#include "ssf/evaluation/degradation_split.h"
#include "ssf/evaluation/evaluation_json.h"
#include "synthetic_trajectories.h"

namespace ssf::evaluation {
namespace {

constexpr TimestampNs kFramePeriod = 50'000'000;  // 20 Hz

FrameLabel label(std::size_t k, std::vector<DegradationKind> kinds) {
  FrameLabel l;
  l.t_ns = static_cast<TimestampNs>(k) * kFramePeriod;
  l.frame_index = k;
  for (const auto kind : kinds) l.applied.push_back({kind, {}});
  return l;
}

// 21 frames on a straight line, 1 m apart. The estimate steps 1 m too, except into
// occluded frames (+0.5 m), blurred frames (+0.2 m), and frame 12 with both (+0.7 m).
struct LabelledCase {
  Trajectory gt;
  Trajectory est;
  std::vector<FrameLabel> labels;
};

LabelledCase labelledCase() {
  LabelledCase c;
  double x = 0.0;
  for (std::size_t k = 0; k <= 20; ++k) {
    std::vector<DegradationKind> kinds;
    double step = 1.0;
    if (k == 3 || k == 7 || k == 12) {
      kinds.push_back(DegradationKind::kOcclusion);
      step += 0.5;
    }
    if (k == 5 || k == 12) {
      kinds.push_back(DegradationKind::kBlurNoise);
      step += 0.2;
    }
    if (k > 0) x += step;
    const TimestampNs t = static_cast<TimestampNs>(k) * kFramePeriod;
    c.gt.push_back({t, SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(static_cast<double>(k), 0, 0))});
    c.est.push_back({t, SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(x, 0, 0))});
    c.labels.push_back(label(k, kinds));
  }
  return c;
}

TEST(Evaluate, SplitsThePerFrameErrorPerDegradation) {
  const LabelledCase c = labelledCase();
  EvaluationOptions options;
  options.alignment = AlignmentMethod::kNone;
  options.kitti.segment_lengths_m = {5};
  const EvaluationResult r = evaluate(c.gt, c.est, options, c.labels);
  const Metric* f2f = r.find("frame_to_frame");
  ASSERT_NE(f2f, nullptr);
  ASSERT_EQ(f2f->translation.size(), 20u);
  EXPECT_NEAR(f2f->translation_by_label.at("clean").mean, 0.0, 1e-12);
  EXPECT_EQ(f2f->translation_by_label.at("clean").count, 16u);
  EXPECT_NEAR(f2f->translation_by_label.at("occlusion").mean, (0.5 + 0.5 + 0.7) / 3.0, 1e-12);
  EXPECT_NEAR(f2f->translation_by_label.at("blur_noise").mean, (0.2 + 0.7) / 2.0, 1e-12);
  EXPECT_NEAR(f2f->translation_by_label.at("all").mean, (0.5 + 0.5 + 0.7 + 0.2) / 20.0, 1e-12);
  EXPECT_EQ(f2f->translation_by_label.count("missing_image"), 0u);
  // The paper's MAE is the mean of this series.
  EXPECT_NEAR(f2f->translation_stats.mean, (0.5 + 0.5 + 0.7 + 0.2) / 20.0, 1e-12);
  // KITTI segments of 5 m: one per 10 frames (starts 0 and 10; start 20 has no end).
  EXPECT_EQ(r.kitti.segments.size(), 2u);
  const Metric* kitti = r.find("kitti");
  ASSERT_NE(kitti, nullptr);
  EXPECT_NEAR(kitti->translation_stats.mean, r.kitti.t_rel_percent, 1e-12);

  const nlohmann::json j = toJson(r);
  EXPECT_NEAR(j["paper"]["translation_mae_m"].get<double>(), f2f->translation_stats.mean, 1e-15);
  EXPECT_EQ(j["metrics"]["frame_to_frame"]["by_degradation"]["occlusion"]["translation"]["count"].get<int>(), 3);
  EXPECT_EQ(j["alignment"]["method"], "none");
}

TEST(Evaluate, LabelsOfSpansCoverEveryFrameAfterTheStart) {
  const std::vector<DegradationMask> frames = {0, 1u << 0, 0, 1u << 2, kUnlabelled};
  EXPECT_EQ(spanMask(frames, 0, 1), 1u);
  EXPECT_EQ(spanMask(frames, 1, 2), 0u);  // the start frame's own label does not count
  EXPECT_EQ(spanMask(frames, 0, 3), (1u << 0) | (1u << 2));
  EXPECT_EQ(spanMask(frames, 3, 4), kUnlabelled);
  const auto groups = groupIndices({0, 1u << 0, kUnlabelled, (1u << 0) | (1u << 1)});
  EXPECT_EQ(groups.at("all").size(), 4u);
  EXPECT_EQ(groups.at("clean"), std::vector<std::size_t>{0});
  EXPECT_EQ(groups.at("occlusion"), (std::vector<std::size_t>{1, 3}));
  EXPECT_EQ(groups.at("blur_noise"), std::vector<std::size_t>{3});
}

TEST(Evaluate, LabelsMatchPosesByNearestTimeWithinTolerance) {
  const std::vector<FrameLabel> labels = {label(0, {}), label(1, {DegradationKind::kMissingImu})};
  const std::vector<TimestampNs> times = {1'000'000, kFramePeriod - 2'000'000, 3 * kFramePeriod};
  const auto masks = masksAtTimes(labels, times, 5'000'000);
  EXPECT_EQ(masks[0], 0u);
  EXPECT_EQ(masks[1], 1u << static_cast<unsigned>(DegradationKind::kMissingImu));
  EXPECT_EQ(masks[2], kUnlabelled);
}

TEST(Evaluate, Sim3RemovesAScaleDriftThatSe3Keeps) {
  Trajectory gt;
  Trajectory est;
  const std::vector<SE3> poses = test::wigglyTrajectory(200);
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const TimestampNs t = static_cast<TimestampNs>(k) * kFramePeriod;
    gt.push_back({t, poses[k]});
    est.push_back({t, SE3(poses[k].rotation(), 0.5 * poses[k].translation())});
  }
  EvaluationOptions options;
  options.kitti.segment_lengths_m = {5, 10};
  options.alignment = AlignmentMethod::kSim3;
  const EvaluationResult sim3 = evaluate(gt, est, options);
  EXPECT_NEAR(sim3.alignment.scale, 2.0, 1e-9);
  EXPECT_NEAR(sim3.find("ate")->translation_stats.rmse, 0.0, 1e-9);
  EXPECT_NEAR(sim3.kitti.t_rel_percent, 0.0, 1e-6);  // relative metrics see the corrected scale
  options.alignment = AlignmentMethod::kSe3;
  const EvaluationResult se3 = evaluate(gt, est, options);
  EXPECT_GT(se3.find("ate")->translation_stats.rmse, 0.5);
  EXPECT_GT(se3.kitti.t_rel_percent, 10.0);  // half-length relative motions: tens of percent
}

}  // namespace
}  // namespace ssf::evaluation

namespace ssf::evaluation {
namespace {

TEST(Evaluate, RpePairsFollowTheEstimatesPathUnlessAskedForTheReference) {
  // Ground truth 1 m steps; estimate steps 1.1, 1.0, 1.2, 0.9 m. evo_rpe --delta 1 picks
  // indices where the accumulated path reaches 1 m: on the estimate 1, 2, 3 (the last
  // 0.9 m step never reaches it) -> 2 pairs; on the reference 1, 2, 3, 4 -> 3 pairs.
  Trajectory gt;
  Trajectory est;
  const double xs[] = {0.0, 1.1, 2.1, 3.3, 4.2};
  for (int k = 0; k < 5; ++k) {
    const TimestampNs t = k * kFramePeriod;
    gt.push_back({t, SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(k, 0, 0))});
    est.push_back({t, SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(xs[k], 0, 0))});
  }
  EvaluationOptions options;
  options.alignment = AlignmentMethod::kNone;
  options.rpe.deltas_m = {1.0};
  const EvaluationResult by_estimate = evaluate(gt, est, options);
  ASSERT_EQ(by_estimate.find("rpe_1m")->translation.size(), 2u);
  EXPECT_NEAR(by_estimate.find("rpe_1m")->translation[0], 0.0, 1e-12);  // (1, 2): 1.0 vs 1.0
  EXPECT_NEAR(by_estimate.find("rpe_1m")->translation[1], 0.2, 1e-12);  // (2, 3): 1.2 vs 1.0
  options.rpe.pairs_from_reference = true;
  const EvaluationResult by_reference = evaluate(gt, est, options);
  ASSERT_EQ(by_reference.find("rpe_1m")->translation.size(), 3u);
  EXPECT_NEAR(by_reference.find("rpe_1m")->translation[2], 0.1, 1e-12);  // (3, 4): 0.9 vs 1.0
}

}  // namespace
}  // namespace ssf::evaluation
