// Event planning: observed rates within binomial bounds, durations, what a label records,
// parameter ranges, determinism.
#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "ssf/degradations/degradation_plan.h"
#include "ssf/degradations/imu_degradations.h"
#include "ssf/core/so3.h"
#include "test_images.h"

namespace ssf {
namespace {

PlanInput manyFrames(std::size_t n) {
  PlanInput in;
  in.frame_times_ns = test::frameTimes(1'000'000'000, n, 20.0);
  in.image_width = 752;
  in.image_height = 480;
  return in;
}

std::size_t countWith(const std::vector<FrameLabel>& labels, DegradationKind kind) {
  std::size_t count = 0;
  for (const auto& label : labels) count += label.has(kind);
  return count;
}

void expectBinomial(double count, double n, double p, const std::string& what) {
  EXPECT_NEAR(count, n * p, 4.0 * std::sqrt(n * p * (1.0 - p))) << what << ": " << count << " of " << n;
}

TEST(DegradationPlan, RatesOfThePresetAllLieInBinomialBounds) {
  const std::size_t n = 20000;
  for (const std::uint64_t seed : {3ull, 4ull}) {
    DegradationConfig config = degradationPreset("all");
    config.seed = seed;
    const auto labels = planDegradations(manyFrames(n), config);
    ASSERT_EQ(labels.size(), n);
    const double p = 0.05;
    const double frames = static_cast<double>(n);
    const double windows = frames - 1;  // frame 0 has no IMU window
    // Missing kinds are drawn alone; the others are recorded only when their
    // measurement is present: p (1 - p).
    expectBinomial(countWith(labels, DegradationKind::kMissingImage), frames, p, "missing_image");
    expectBinomial(countWith(labels, DegradationKind::kOcclusion), frames, p * (1 - p), "occlusion");
    expectBinomial(countWith(labels, DegradationKind::kBlurNoise), frames, p * (1 - p), "blur_noise");
    expectBinomial(countWith(labels, DegradationKind::kMissingImu), windows, p, "missing_imu");
    expectBinomial(countWith(labels, DegradationKind::kImuNoiseBias), windows, p * (1 - p), "imu_noise_bias");
    expectBinomial(countWith(labels, DegradationKind::kSpatialMisalignment), windows, p * (1 - p), "spatial");
    expectBinomial(countWith(labels, DegradationKind::kTemporalMisalignment), windows, p * (1 - p), "temporal");
    // Kinds are independent: both occlusion and blur on one frame at p^2 (1 - p).
    std::size_t both = 0;
    for (const auto& l : labels) both += l.has(DegradationKind::kOcclusion) && l.has(DegradationKind::kBlurNoise);
    expectBinomial(both, frames, p * p * (1 - p), "occlusion and blur");
  }
}

TEST(DegradationPlan, RateFollowsTheConfiguredProbability) {
  for (const double p : {0.01, 0.3, 0.75}) {
    DegradationConfig config;
    config.occlusion.event.probability = p;
    config.temporal_misalignment.event.probability = p;
    const auto labels = planDegradations(manyFrames(5000), config);
    expectBinomial(countWith(labels, DegradationKind::kOcclusion), 5000, p, "occlusion");
    expectBinomial(countWith(labels, DegradationKind::kTemporalMisalignment), 4999, p, "temporal");
    EXPECT_EQ(countWith(labels, DegradationKind::kBlurNoise), 0u);
  }
}

TEST(DegradationPlan, EventsLastTheirDurationWithOneSetOfParameters) {
  DegradationConfig config;
  config.spatial_misalignment.event = {0.1, 3};
  const std::size_t n = 10000;
  const auto labels = planDegradations(manyFrames(n), config);
  // A frame is covered when an event started at it or at one of the two before: 1 - 0.9^3.
  expectBinomial(countWith(labels, DegradationKind::kSpatialMisalignment), n - 1, 1 - std::pow(0.9, 3), "covered");
  std::map<double, std::vector<std::size_t>> by_start;
  for (std::size_t k = 0; k < n; ++k) {
    if (const auto* e = labels[k].find(DegradationKind::kSpatialMisalignment)) by_start[e->parameters.at("event_start")].push_back(k);
  }
  for (const auto& [start, frames] : by_start) {
    const auto s = static_cast<std::size_t>(start);
    ASSERT_GE(frames.size(), 1u);
    ASSERT_LE(frames.size(), 3u);
    EXPECT_EQ(frames.front(), s);
    for (std::size_t i = 0; i < frames.size(); ++i) {
      EXPECT_EQ(frames[i], s + i);  // contiguous from the start
      EXPECT_EQ(labels[frames[i]].find(DegradationKind::kSpatialMisalignment)->parameters,
                labels[s].find(DegradationKind::kSpatialMisalignment)->parameters);
    }
  }
}

TEST(DegradationPlan, LabelsRecordOnlyWhatCanHappen) {
  DegradationConfig config;
  for (double* p : {&config.occlusion.event.probability, &config.blur_noise.event.probability,
                    &config.missing_image.event.probability, &config.imu_noise_bias.event.probability,
                    &config.missing_imu.event.probability, &config.spatial_misalignment.event.probability,
                    &config.temporal_misalignment.event.probability}) {
    *p = 0.5;
  }
  const auto labels = planDegradations(manyFrames(2000), config);
  for (const DegradationKind kind : {DegradationKind::kImuNoiseBias, DegradationKind::kMissingImu,
                                     DegradationKind::kSpatialMisalignment, DegradationKind::kTemporalMisalignment}) {
    EXPECT_FALSE(labels[0].has(kind)) << "frame 0 has no IMU window";
  }
  std::size_t missing_images = 0, missing_imu = 0;
  for (const auto& l : labels) {
    if (l.has(DegradationKind::kMissingImage)) {
      ++missing_images;
      EXPECT_FALSE(l.has(DegradationKind::kOcclusion));
      EXPECT_FALSE(l.has(DegradationKind::kBlurNoise));
    }
    if (l.has(DegradationKind::kMissingImu)) {
      ++missing_imu;
      EXPECT_FALSE(l.has(DegradationKind::kImuNoiseBias));
      EXPECT_FALSE(l.has(DegradationKind::kSpatialMisalignment));
      EXPECT_FALSE(l.has(DegradationKind::kTemporalMisalignment));
    }
    for (std::size_t i = 1; i < l.applied.size(); ++i) EXPECT_LT(l.applied[i - 1].kind, l.applied[i].kind);
  }
  EXPECT_GT(missing_images, 800u);
  EXPECT_GT(missing_imu, 800u);
}

TEST(DegradationPlan, ParametersStayInTheirRanges) {
  DegradationConfig config = degradationPreset("all");
  config.spatial_misalignment.event.probability = 0.5;
  config.spatial_misalignment.min_angle_deg = 2.0;
  config.temporal_misalignment.event.probability = 0.5;
  config.imu_noise_bias.event.probability = 0.5;
  const auto labels = planDegradations(manyFrames(4000), config);
  double smallest_angle = 180, largest_angle = 0;
  int positive_shifts = 0, negative_shifts = 0;
  for (const auto& l : labels) {
    if (const auto* e = l.find(DegradationKind::kSpatialMisalignment)) {
      const double angle = e->parameters.at("angle_deg");
      smallest_angle = std::min(smallest_angle, angle);
      largest_angle = std::max(largest_angle, angle);
      EXPECT_NEAR(so3::angle(Eigen::Quaterniond(misalignmentRotation(*e))) * 180.0 / M_PI, angle, 1e-9);
    }
    if (const auto* e = l.find(DegradationKind::kTemporalMisalignment)) {
      const double shift = e->parameters.at("shift_ns");
      EXPECT_GE(std::abs(shift), 0.01e9);
      EXPECT_LE(std::abs(shift), 0.05e9);
      (shift > 0 ? positive_shifts : negative_shifts)++;
    }
    if (const auto* e = l.find(DegradationKind::kImuNoiseBias)) {
      const Eigen::Vector3d b(e->parameters.at("gyro_bias_x"), e->parameters.at("gyro_bias_y"),
                              e->parameters.at("gyro_bias_z"));
      EXPECT_NEAR(b.norm(), 0.05, 1e-12);
      EXPECT_EQ(e->parameters.at("accel_noise_std"), 0.5);
    }
  }
  EXPECT_GE(smallest_angle, 2.0);
  EXPECT_LT(smallest_angle, 2.5);  // ~2000 draws fill [2, 10]
  EXPECT_LE(largest_angle, 10.0);
  EXPECT_GT(largest_angle, 9.5);
  EXPECT_GT(positive_shifts, 100);
  EXPECT_GT(negative_shifts, 100);
}

TEST(DegradationPlan, SameSeedSameLabelsOtherSeedOtherLabels) {
  DegradationConfig config = degradationPreset("all");
  config.seed = 3;
  const auto a = planDegradations(manyFrames(1000), config);
  const auto b = planDegradations(manyFrames(1000), config);
  config.seed = 4;
  const auto c = planDegradations(manyFrames(1000), config);
  std::size_t differing = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].applied.size(), b[k].applied.size());
    for (std::size_t j = 0; j < a[k].applied.size(); ++j) {
      EXPECT_EQ(a[k].applied[j].kind, b[k].applied[j].kind);
      EXPECT_EQ(a[k].applied[j].parameters, b[k].applied[j].parameters);
    }
    differing += a[k].applied.size() != c[k].applied.size();
  }
  EXPECT_GT(differing, 100u);
}

TEST(DegradationPlan, ImageKindsNeedAnImageSize) {
  DegradationConfig config = degradationPreset("vision");
  PlanInput in = manyFrames(10);
  in.image_width = 0;
  EXPECT_THROW(planDegradations(in, config), std::invalid_argument);
  PlanInput repeated = manyFrames(10);
  repeated.frame_times_ns[5] = repeated.frame_times_ns[4];
  EXPECT_THROW(planDegradations(repeated, DegradationConfig{}), std::invalid_argument);
}

}  // namespace
}  // namespace ssf
