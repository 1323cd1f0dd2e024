// Slow-drift detection (msckf_consistency_monitor.h): the windowed NIS and rejection
// tests on streams with known statistics, and end to end in the MSCKF on the
// feature-level simulation (a consistent run does not fire; a systematically wrong
// measurement stream does).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "msckf_sim_run.h"
#include "ssf/core/chi_square.h"
#include "ssf/estimator/msckf_consistency_monitor.h"
#include "ssf/core/so3.h"

namespace ssf {
namespace {

constexpr TimestampNs kFrameNs = 50'000'000;  // 20 Hz

// One frame of `features` features with `dof` each, NIS drawn from scale * chi-square(dof).
MsckfUpdateStatistics drawFrame(std::mt19937_64& rng, int features, int dof, double scale) {
  std::normal_distribution<double> normal(0.0, 1.0);
  MsckfUpdateStatistics f;
  for (int i = 0; i < features; ++i) {
    for (int k = 0; k < dof; ++k) f.nis_used += scale * std::pow(normal(rng), 2);
    f.nis_dof += dof;
    ++f.used;
  }
  return f;
}

TEST(MsckfConsistencyMonitor, ConsistentNisNeverFiresOverTwentyMinutes) {
  MsckfConsistencyMonitor monitor;  // defaults: 5 s window, false alarm 1e-6 per window
  std::mt19937_64 rng(3);
  for (int k = 0; k < 20 * 1200; ++k) {
    ASSERT_FALSE(monitor.add(k * kFrameNs, drawFrame(rng, 5, 7, 1.0))) << "frame " << k;
  }
  const MsckfConsistencyWindow w = monitor.window();
  EXPECT_NEAR(w.span_s, 5.0, 0.051);
  EXPECT_EQ(w.dof, 101 * 5 * 7);  // 101 frames inside the 5 s window, ends included
  EXPECT_NEAR(w.nisPerDof(), 1.0, 0.1);
}

TEST(MsckfConsistencyMonitor, InflatedNisFiresWithinOneWindow) {
  MsckfConsistencyMonitor monitor;
  std::mt19937_64 rng(4);
  for (int k = 0; k < 200; ++k) ASSERT_FALSE(monitor.add(k * kFrameNs, drawFrame(rng, 5, 7, 1.0)));
  // Innovations 1.5x larger in std (2.25x in NIS): the window's excess over chi-square is
  // far beyond its 1e-6 quantile once about a second of such frames is in.
  int fired_at = -1;
  std::string reason;
  for (int k = 200; k < 400 && fired_at < 0; ++k) {
    if (const auto r = monitor.add(k * kFrameNs, drawFrame(rng, 5, 7, 2.25))) fired_at = k, reason = *r;
  }
  ASSERT_GE(fired_at, 200);
  EXPECT_LT(fired_at, 200 + 20 * 5) << "should fire within one window";
  EXPECT_NE(reason.find("NIS"), std::string::npos) << reason;
}

// A conservative noise model (NIS/dof 0.02 when healthy, as the KLT front end on rendered
// data): 20 minutes of it never fire; a 6x rise over that baseline, still far below the
// absolute chi-square limit, fires the relative test.
TEST(MsckfConsistencyMonitor, RelativeNisFiresOnARiseOverTheRunsOwnBaseline) {
  MsckfConsistencyMonitor monitor;
  std::mt19937_64 rng(7);
  for (int k = 0; k < 20 * 1200; ++k) ASSERT_FALSE(monitor.add(k * kFrameNs, drawFrame(rng, 5, 7, 0.02))) << "frame " << k;
  int fired_at = -1;
  std::string reason;
  const int start = 20 * 1200;
  for (int k = start; k < start + 400 && fired_at < 0; ++k) {
    if (const auto r = monitor.add(k * kFrameNs, drawFrame(rng, 5, 7, 0.12))) fired_at = k, reason = *r;
  }
  ASSERT_GE(fired_at, start);
  // The window's mean passes 4x the baseline when about 60 % of its 101 frames are new.
  EXPECT_LT(fired_at, start + 101) << reason;
  EXPECT_NE(reason.find("median"), std::string::npos) << reason;
}

TEST(MsckfConsistencyMonitor, NisTestWaitsForEnoughDegreesOfFreedom) {
  MsckfConsistencyOptions options;
  options.min_dof = 1000;
  MsckfConsistencyMonitor monitor(options);
  std::mt19937_64 rng(5);
  // 100 frames x 7 dof = 700 dof in a full window: never enough, however large the NIS.
  for (int k = 0; k < 300; ++k) EXPECT_FALSE(monitor.add(k * kFrameNs, drawFrame(rng, 1, 7, 10.0)));
}

TEST(MsckfConsistencyMonitor, RejectedShareFiresAboveItsLimitOnly) {
  MsckfConsistencyOptions options;
  options.max_rejected_share = 0.3;
  options.min_gated = 50;
  MsckfConsistencyMonitor monitor(options);
  MsckfUpdateStatistics frame;
  frame.used = 4;
  frame.rejected = 1;  // 20 %: below the limit
  for (int k = 0; k < 200; ++k) ASSERT_FALSE(monitor.add(k * kFrameNs, frame));
  frame.used = 2;
  frame.rejected = 3;  // 60 %: the window's share crosses 30 % after a while
  int fired_at = -1;
  std::string reason;
  for (int k = 200; k < 400 && fired_at < 0; ++k) {
    if (const auto r = monitor.add(k * kFrameNs, frame)) fired_at = k, reason = *r;
  }
  // Share after n bad frames of 101: (20 + 2n) / 505 > 0.3 from n = 66 on... with the
  // window sliding: rejected = (101 - n) + 3n over 5 * 101 gated, > 151.5 when n > 25.
  EXPECT_EQ(fired_at, 200 + 25);
  EXPECT_NE(reason.find("rejected"), std::string::npos) << reason;
}

TEST(MsckfConsistencyMonitor, DisabledNeverFires) {
  MsckfConsistencyOptions options;
  options.enabled = false;
  options.max_rejected_share = 0.0;
  MsckfConsistencyMonitor monitor(options);
  std::mt19937_64 rng(6);
  for (int k = 0; k < 400; ++k) EXPECT_FALSE(monitor.add(k * kFrameNs, drawFrame(rng, 5, 7, 100.0)));
}

using test::FeatureSimOptions;
using test::FeatureSimulation;
using test::runMsckfOnSimulation;

FeatureSimOptions run(std::uint64_t seed) {
  FeatureSimOptions options;
  options.duration_s = 30.0;
  options.seed = seed;
  return options;
}

// Consistent measurements: no slow-drift failure on several seeds.
TEST(MsckfConsistencyInFilter, CleanSimulatedRunsDoNotFire) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const FeatureSimulation sim(run(seed));
    MsckfFilter filter(test::simulationFilterOptions(sim));
    const test::SimRunResult result = runMsckfOnSimulation(sim, filter.options(), seed, &filter);
    ASSERT_TRUE(result.finite);
    EXPECT_EQ(filter.failures().size(), 0u) << "seed " << seed << ": " << (filter.failures().empty() ? "" : filter.failures()[0].reason);
  }
}

// Runs the filter on `sim` with the camera turning away from its calibrated mounting after
// `from_s`, at `rate_deg_s` about the camera's x axis (a loose mount): every observation is
// rotated by the angle accumulated so far. A consistent stream before, a systematically
// wrong one after: the gyro says the camera does not turn, the features say it does.
// The filter assumes 0.7 px feature noise where the features carry 0.09 px, the ratio
// measured for the KLT front end on rendered data (bench/msckf_rendered_bench.cpp): a
// healthy window's NIS/dof is then about (0.09 / 0.7)^2 = 0.017.
std::vector<FailureEvent> runWithLooseCamera(const FeatureSimulation& sim, double from_s, double rate_deg_s) {
  MsckfOptions options = test::simulationFilterOptions(sim);
  options.pixel_noise_px = 0.7;
  MsckfFilter filter(options);
  filter.initialize(sim.trueState(0));
  std::size_t next_imu = 0;
  for (const test::SimFrame& frame : sim.frames()) {
    while (next_imu < sim.imu().size() && sim.imu()[next_imu].t_ns <= frame.t_ns) filter.feedImu(sim.imu()[next_imu++]);
    if (next_imu < sim.imu().size()) filter.feedImu(sim.imu()[next_imu++]);
    FrameObservations observations = frame.observations;
    const double angle_rad = std::max(0.0, nsToSeconds(frame.t_ns) - from_s) * rate_deg_s * M_PI / 180.0;
    const Eigen::Matrix3d R = so3::exp(Eigen::Vector3d(angle_rad, 0.0, 0.0));
    for (FeatureObservation& o : observations) {
      const Eigen::Vector3d ray = R * o.xy.homogeneous();
      o.xy = ray.head<2>() / ray.z();
    }
    filter.feedFrame(frame.t_ns, observations, frame.missing);
  }
  return filter.failures();
}

TEST(MsckfConsistencyInFilter, LooseCameraMountFires) {
  FeatureSimOptions sim_options = run(2);
  sim_options.pixel_noise_px = 0.09;
  const FeatureSimulation sim(sim_options);
  EXPECT_TRUE(runWithLooseCamera(sim, 1e9, 0.0).empty());
  const std::vector<FailureEvent> failures = runWithLooseCamera(sim, 15.0, 0.5);
  ASSERT_GE(failures.size(), 1u);
  for (const FailureEvent& f : failures) std::printf("failure at %.2f s: %s\n", nsToSeconds(f.t_ns), f.reason.c_str());
  EXPECT_EQ(failures.front().reason.rfind("slow drift: ", 0), 0u) << failures.front().reason;
  EXPECT_GE(nsToSeconds(failures.front().t_ns), 15.0);
  EXPECT_LT(nsToSeconds(failures.front().t_ns), 20.0) << failures.front().reason;
}

}  // namespace
}  // namespace ssf
