// IMU kinds measured on the stream they produce: bias in a static mean, rotation
// recovered by Kabsch, time shift by cross-correlation, missing windows removed exactly.
#include <cmath>
#include <map>

#include <Eigen/SVD>
#include <gtest/gtest.h>

#include "ssf/datasets/euroc.h"
#include "ssf/degradations/degradation_plan.h"
#include "ssf/degradations/imu_degradations.h"
#include "ssf/core/so3.h"
#include "test_data.h"
#include "test_images.h"

namespace ssf {
namespace {

constexpr TimestampNs kT0 = 1'000'000'000'000;

struct Degraded {
  std::vector<ImuSample> clean, degraded;
  std::vector<TimestampNs> frames;
  std::vector<FrameLabel> labels;
};

Degraded degrade(std::vector<ImuSample> clean, std::vector<TimestampNs> frames, const DegradationConfig& config) {
  PlanInput in;
  in.frame_times_ns = frames;
  Degraded d{std::move(clean), {}, std::move(frames), {}};
  d.labels = planDegradations(in, config);
  d.degraded = degradeImuStream(d.clean, d.frames, d.labels, config.seed);
  return d;
}

// Samples of window k (t in (t_{k-1}, t_k]), found by a plain scan.
std::vector<std::size_t> windowIndices(const std::vector<ImuSample>& imu, TimestampNs start, TimestampNs end) {
  std::vector<std::size_t> indices;
  for (std::size_t i = 0; i < imu.size(); ++i) {
    if (imu[i].t_ns > start && imu[i].t_ns <= end) indices.push_back(i);
  }
  return indices;
}

// Groups frames by the event that covers them (event_start) for one kind.
std::map<std::size_t, std::vector<std::size_t>> eventsOf(const std::vector<FrameLabel>& labels, DegradationKind kind) {
  std::map<std::size_t, std::vector<std::size_t>> events;
  for (std::size_t k = 0; k < labels.size(); ++k) {
    if (const auto* e = labels[k].find(kind)) events[static_cast<std::size_t>(e->parameters.at("event_start"))].push_back(k);
  }
  return events;
}

Eigen::Vector3d gyroBias(const AppliedDegradation& e) {
  return {e.parameters.at("gyro_bias_x"), e.parameters.at("gyro_bias_y"), e.parameters.at("gyro_bias_z")};
}

TEST(ImuNoiseBias, BiasShowsInTheMeanOfAStaticStretch) {
  // Static IMU with white noise like EuRoC's (gyro 2e-3 rad/s, accel 2e-2 m/s^2 per sample).
  std::vector<ImuSample> clean = test::syntheticImu(kT0, 31.0, false);
  CounterRng rng{77};
  for (auto& s : clean) {
    for (int a = 0; a < 3; ++a) {
      s.gyro[a] += 2e-3 * rng.normal();
      s.accel[a] += 2e-2 * rng.normal();
    }
  }
  DegradationConfig config;
  config.seed = 5;
  config.imu_noise_bias.event = {0.02, 1000000};  // long events: stretches with one bias
  const Degraded d = degrade(clean, test::frameTimes(kT0 + 500'000'000, 600, 20.0), config);
  int checked = 0;
  for (const auto& [start, frames] : eventsOf(d.labels, DegradationKind::kImuNoiseBias)) {
    if (frames.size() < 20) continue;
    std::vector<std::size_t> samples;
    for (const std::size_t k : frames) {
      for (const std::size_t i : windowIndices(d.degraded, d.frames[k - 1], d.frames[k])) samples.push_back(i);
    }
    const double n = static_cast<double>(samples.size());
    Eigen::Vector3d gyro_mean = Eigen::Vector3d::Zero(), accel_mean = Eigen::Vector3d::Zero();
    double accel_noise_sq = 0.0;
    for (const std::size_t i : samples) {
      gyro_mean += d.degraded[i].gyro / n;
      accel_mean += d.degraded[i].accel / n;
      accel_noise_sq += (d.degraded[i].accel - d.clean[i].accel).squaredNorm();
    }
    const Eigen::Vector3d bias = gyroBias(*d.labels[frames.front()].find(DegradationKind::kImuNoiseBias));
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(gyro_mean[a], bias[a], 4.0 * 2e-3 / std::sqrt(n)) << "axis " << a << " event " << start;
      EXPECT_NEAR(accel_mean[a], a == 2 ? 9.81 : 0.0, 4.0 * std::hypot(0.5, 2e-2) / std::sqrt(n));
    }
    const double accel_std = std::sqrt(accel_noise_sq / (3.0 * n));
    EXPECT_NEAR(accel_std, 0.5, 4.0 * 0.5 / std::sqrt(2.0 * 3.0 * n));
    ++checked;
  }
  EXPECT_GE(checked, 3);
}

TEST(ImuNoiseBias, BiasShowsInTheStaticStartOfRealEuRoC) {
  SSF_REQUIRE_SHARED_DATA("euroc/V1_01_easy_excerpt");
  const Sequence seq = readEurocAsl(test::sharedDataDir() / "euroc/V1_01_easy_excerpt");
  std::vector<TimestampNs> frames;
  for (const auto& f : seq.cameras.at(0).frames) frames.push_back(f.t_ns + seq.cameras[0].calibration.time_offset_ns);
  ASSERT_GE(frames.size(), 90u);
  // The platform stands still during the excerpt: the clean static mean is its own gyro bias.
  const auto stretch = windowIndices(seq.imu, frames.front(), frames.back());
  Eigen::Vector3d clean_mean = Eigen::Vector3d::Zero();
  for (const auto i : stretch) clean_mean += seq.imu[i].gyro / static_cast<double>(stretch.size());
  Eigen::Vector3d clean_var = Eigen::Vector3d::Zero();
  for (const auto i : stretch) clean_var += (seq.imu[i].gyro - clean_mean).cwiseAbs2() / static_cast<double>(stretch.size());

  DegradationConfig config;
  config.seed = 9;
  config.imu_noise_bias.event.probability = 1.0;  // a new bias every window
  const Degraded d = degrade(seq.imu, frames, config);
  int checked = 0;
  for (std::size_t k = 1; k < frames.size(); ++k) {
    const auto* e = d.labels[k].find(DegradationKind::kImuNoiseBias);
    ASSERT_NE(e, nullptr);
    const auto window = windowIndices(d.degraded, frames[k - 1], frames[k]);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto i : window) mean += d.degraded[i].gyro / static_cast<double>(window.size());
    const Eigen::Vector3d recovered = mean - clean_mean;
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(recovered[a], gyroBias(*e)[a], 4.5 * std::sqrt(clean_var[a] / static_cast<double>(window.size())))
          << "frame " << k << " axis " << a;
    }
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<int>(frames.size()) - 1);
}

TEST(SpatialMisalignment, KabschOnCleanVersusDegradedRecoversTheLabelledRotation) {
  DegradationConfig config;
  config.seed = 21;
  config.spatial_misalignment.event.probability = 0.3;
  const Degraded d = degrade(test::syntheticImu(kT0, 6.0, true), test::frameTimes(kT0 + 200'000'000, 100, 20.0), config);
  int checked = 0;
  for (std::size_t k = 1; k < d.labels.size(); ++k) {
    const auto* e = d.labels[k].find(DegradationKind::kSpatialMisalignment);
    const auto window = windowIndices(d.clean, d.frames[k - 1], d.frames[k]);
    if (!e) {
      for (const auto i : window) EXPECT_EQ(d.degraded[i].gyro, d.clean[i].gyro);
      continue;
    }
    // Kabsch: R = argmin sum |d_i - R c_i|^2 over the window's gyro and accelerometer vectors.
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    for (const auto i : window) {
      H += d.degraded[i].gyro * d.clean[i].gyro.transpose() + d.degraded[i].accel * d.clean[i].accel.transpose();
    }
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d fix = Eigen::Matrix3d::Identity();
    fix(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() > 0 ? 1.0 : -1.0;
    const Eigen::Matrix3d R = svd.matrixU() * fix * svd.matrixV().transpose();
    const double angle_deg = std::acos(std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0)) * 180.0 / M_PI;
    EXPECT_NEAR(angle_deg, e->parameters.at("angle_deg"), 1e-6) << "frame " << k;
    const Eigen::Vector3d phi = so3::log(R);
    EXPECT_NEAR(phi.x(), e->parameters.at("rx"), 1e-8);
    EXPECT_NEAR(phi.y(), e->parameters.at("ry"), 1e-8);
    EXPECT_NEAR(phi.z(), e->parameters.at("rz"), 1e-8);
    ++checked;
  }
  EXPECT_GE(checked, 15);
}

TEST(TemporalMisalignment, CrossCorrelationOfCleanAndDegradedGyroRecoversTheShift) {
  DegradationConfig config;
  config.seed = 8;
  config.temporal_misalignment.event = {0.02, 20};  // one-second events
  config.temporal_misalignment.max_shift_s = 0.1;
  const Degraded d = degrade(test::syntheticImu(kT0, 41.0, true), test::frameTimes(kT0 + 500'000'000, 800, 20.0), config);
  constexpr int kMaxLag = 30;  // samples (150 ms)
  int checked = 0;
  for (const auto& [start, frames] : eventsOf(d.labels, DegradationKind::kTemporalMisalignment)) {
    if (frames.size() < 8) continue;
    std::vector<std::size_t> samples;
    for (const std::size_t k : frames) {
      for (const std::size_t i : windowIndices(d.degraded, d.frames[k - 1], d.frames[k])) samples.push_back(i);
    }
    auto correlation = [&](int lag) {  // normalised, over the three gyro axes
      double dc = 0, dd = 0, cc = 0;
      for (const std::size_t i : samples) {
        const Eigen::Vector3d& c = d.clean.at(static_cast<std::size_t>(static_cast<long>(i) + lag)).gyro;
        dc += d.degraded[i].gyro.dot(c);
        dd += d.degraded[i].gyro.squaredNorm();
        cc += c.squaredNorm();
      }
      return dc / std::sqrt(dd * cc);
    };
    int best = -kMaxLag;
    for (int lag = -kMaxLag; lag <= kMaxLag; ++lag) best = correlation(lag) > correlation(best) ? lag : best;
    ASSERT_GT(best, -kMaxLag);
    ASSERT_LT(best, kMaxLag);
    // Sub-sample peak by a parabola through the three best lags.
    const double rm = correlation(best - 1), r0 = correlation(best), rp = correlation(best + 1);
    const double peak = best + 0.5 * (rm - rp) / (rm - 2.0 * r0 + rp);
    const double recovered_ns = peak * 5e6;  // 200 Hz
    const double label_ns = d.labels[frames.front()].find(DegradationKind::kTemporalMisalignment)->parameters.at("shift_ns");
    EXPECT_NEAR(recovered_ns, label_ns, 0.5e6) << "event at frame " << start;
    ++checked;
  }
  EXPECT_GE(checked, 5);
}

TEST(MissingImu, RemovesExactlyTheSamplesOfTheWindow) {
  DegradationConfig config;
  config.seed = 2;
  config.missing_imu.event.probability = 0.1;
  for (const TimestampNs td : {TimestampNs{0}, TimestampNs{2'500'000}}) {
    std::vector<TimestampNs> frames = test::frameTimes(kT0 + 100'000'000, 200, 20.0);
    for (auto& t : frames) t += td;  // IMU clock
    const Degraded d = degrade(test::syntheticImu(kT0, 11.0, true), frames, config);
    std::vector<char> removed(d.clean.size(), 0);
    std::size_t windows = 0;
    for (std::size_t k = 1; k < frames.size(); ++k) {
      if (!d.labels[k].has(DegradationKind::kMissingImu)) continue;
      ++windows;
      const auto window = windowIndices(d.clean, frames[k - 1], frames[k]);
      EXPECT_EQ(window.size(), 10u);  // 50 ms at 200 Hz
      for (const auto i : window) removed[i] = 1;
    }
    EXPECT_GT(windows, 5u);
    std::vector<ImuSample> expected;
    for (std::size_t i = 0; i < d.clean.size(); ++i) {
      if (!removed[i]) expected.push_back(d.clean[i]);
    }
    ASSERT_EQ(d.degraded.size(), expected.size());
    EXPECT_EQ(d.clean.size() - d.degraded.size(), 10 * windows);
    for (std::size_t i = 0; i < expected.size(); ++i) {
      EXPECT_EQ(d.degraded[i].t_ns, expected[i].t_ns);
      EXPECT_EQ(d.degraded[i].gyro, expected[i].gyro);
      EXPECT_EQ(d.degraded[i].accel, expected[i].accel);
    }
  }
}

TEST(ImuDegradations, InterpolationIsLinearAndHeldAtTheEnds) {
  const auto imu = test::syntheticImu(kT0, 1.0, true);
  const ImuSample mid = interpolateImu(imu, imu[3].t_ns + 1'250'000);  // a quarter of the way to [4]
  EXPECT_TRUE(mid.gyro.isApprox(0.75 * imu[3].gyro + 0.25 * imu[4].gyro, 1e-14));
  EXPECT_EQ(interpolateImu(imu, kT0 - 1).accel, imu.front().accel);
  EXPECT_EQ(interpolateImu(imu, imu.back().t_ns + 7).gyro, imu.back().gyro);
  const SampleRange r = samplesInWindow(imu, imu[2].t_ns, imu[5].t_ns);
  EXPECT_EQ(r.begin, 3u);
  EXPECT_EQ(r.end, 6u);
}

}  // namespace
}  // namespace ssf
