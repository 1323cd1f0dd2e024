// Stream statistics against hand-counted timelines.
#include <vector>

#include <gtest/gtest.h>

#include "ssf/datasets/sequence_stats.h"

namespace ssf {
namespace {

constexpr TimestampNs kMs = 1'000'000;

ImuSample imuAt(TimestampNs t_ns) {
  ImuSample sample;  // zero readings; only the time matters here
  sample.t_ns = t_ns;
  return sample;
}

TEST(SequenceStats, CountsGapsDropsAndDuplicates) {
  // Intervals 10, 10, 10, 40 (3 samples missing), 10, 0 (duplicate), 10 ms.
  const std::vector<TimestampNs> t = {0, 10 * kMs, 20 * kMs, 30 * kMs, 70 * kMs, 80 * kMs, 80 * kMs, 90 * kMs};
  const StreamStats s = computeStreamStats("imu0", t);
  EXPECT_EQ(s.name, "imu0");
  EXPECT_EQ(s.count, 8u);
  EXPECT_EQ(s.first_ns, 0);
  EXPECT_EQ(s.last_ns, 90 * kMs);
  EXPECT_DOUBLE_EQ(s.duration_s, 0.09);
  EXPECT_DOUBLE_EQ(s.median_period_s, 0.01);
  EXPECT_DOUBLE_EQ(s.median_rate_hz, 100.0);
  EXPECT_EQ(s.gap_count, 1u);
  EXPECT_DOUBLE_EQ(s.largest_gap_s, 0.04);
  EXPECT_EQ(s.dropped_estimate, 3u);
  EXPECT_EQ(s.duplicate_count, 1u);
}

TEST(SequenceStats, GapFactorDecidesWhatIsAGap) {
  // Intervals 10, 10, 14, 16, 10 ms: with factor 1.5, only 16 > 15 is a gap (round(1.6) - 1 = 1 dropped).
  const std::vector<TimestampNs> t = {0, 10 * kMs, 20 * kMs, 34 * kMs, 50 * kMs, 60 * kMs};
  const StreamStats s = computeStreamStats("cam0", t);
  EXPECT_EQ(s.gap_count, 1u);
  EXPECT_DOUBLE_EQ(s.largest_gap_s, 0.016);
  EXPECT_EQ(s.dropped_estimate, 1u);
  SequenceStatsOptions lenient;
  lenient.gap_factor = 2.0;
  EXPECT_EQ(computeStreamStats("cam0", t, lenient).gap_count, 0u);
}

TEST(SequenceStats, MedianOfAnEvenNumberOfIntervalsIsTheMeanOfTheMiddleTwo) {
  const std::vector<TimestampNs> t = {0, 10 * kMs, 30 * kMs};  // 10 and 20 ms
  const StreamStats s = computeStreamStats("x", t);
  EXPECT_DOUBLE_EQ(s.median_period_s, 0.015);
  EXPECT_EQ(s.gap_count, 0u);  // 20 ms < 1.5 x 15 ms
}

TEST(SequenceStats, EmptyAndSingleSampleStreams) {
  const StreamStats empty = computeStreamStats("x", {});
  EXPECT_EQ(empty.count, 0u);
  EXPECT_EQ(empty.median_rate_hz, 0.0);
  const StreamStats one = computeStreamStats("x", {5 * kMs});
  EXPECT_EQ(one.count, 1u);
  EXPECT_EQ(one.first_ns, 5 * kMs);
  EXPECT_EQ(one.duration_s, 0.0);
  EXPECT_EQ(one.median_rate_hz, 0.0);
}

TEST(SequenceStats, GroundTruthCoverageSkipsItsGaps) {
  Sequence sequence;
  sequence.imu_calibration.name = "imu0";
  for (int i = 0; i <= 100; ++i) sequence.imu.push_back(imuAt(i * 10 * kMs));  // 0 .. 1 s at 100 Hz
  // Ground truth at 10 Hz from 0.2 to 0.9 s with 0.6 s missing (a 0.2 s gap).
  for (const int ms : {200, 300, 400, 500, 700, 800, 900}) {
    GroundTruthState state;
    state.t_ns = ms * kMs;
    sequence.ground_truth.push_back(state);
  }
  CameraStream camera;
  camera.calibration.name = "cam0";
  camera.frames = {{300 * kMs, "a.png"}, {350 * kMs, "b.png"}, {400 * kMs, "c.png"}};
  sequence.cameras.push_back(camera);

  const SequenceStats stats = computeSequenceStats(sequence);
  ASSERT_EQ(stats.cameras.size(), 1u);
  EXPECT_EQ(stats.cameras[0].count, 3u);
  EXPECT_DOUBLE_EQ(stats.cameras[0].median_rate_hz, 20.0);
  EXPECT_EQ(stats.imu.count, 101u);
  ASSERT_TRUE(stats.ground_truth.has_value());
  EXPECT_EQ(stats.ground_truth->gap_count, 1u);
  EXPECT_EQ(stats.ground_truth->dropped_estimate, 1u);

  ASSERT_EQ(stats.coverage.size(), 2u);
  const Coverage& imu = stats.coverage[0];
  EXPECT_EQ(imu.stream, "imu0");
  EXPECT_DOUBLE_EQ(imu.range_s, 1.0);
  EXPECT_NEAR(imu.covered_s, 0.5, 1e-12);  // 0.2..0.5 and 0.7..0.9
  EXPECT_NEAR(imu.fraction, 0.5, 1e-12);
  EXPECT_NEAR(imu.uncovered_start_s, 0.2, 1e-12);
  EXPECT_NEAR(imu.uncovered_end_s, 0.1, 1e-12);
  const Coverage& cam = stats.coverage[1];
  EXPECT_EQ(cam.stream, "cam0");
  EXPECT_NEAR(cam.fraction, 1.0, 1e-12);
  EXPECT_EQ(cam.uncovered_start_s, 0.0);
  EXPECT_EQ(cam.uncovered_end_s, 0.0);
}

TEST(SequenceStats, NoGroundTruthMeansNoCoverage) {
  Sequence sequence;
  sequence.imu = {imuAt(0), imuAt(5 * kMs)};
  const SequenceStats stats = computeSequenceStats(sequence);
  EXPECT_FALSE(stats.ground_truth.has_value());
  EXPECT_TRUE(stats.coverage.empty());
  EXPECT_DOUBLE_EQ(stats.imu.median_rate_hz, 200.0);
}

}  // namespace
}  // namespace ssf
