// IMU synthesis: integrating the noise-free samples reproduces the ground truth, and the
// noise of a long static stretch has the configured densities (Allan variance).
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "ssf/core/so3.h"
#include "ssf/simulator/imu_synthesizer.h"
#include "ssf/simulator/scenario.h"
#include "ssf/simulator/spline_trajectory.h"

namespace ssf::simulator {
namespace {

struct State {
  Eigen::Quaterniond q;
  Eigen::Vector3d v, p;
};
struct Derivative {
  Eigen::Vector4d dq;  // w, x, y, z
  Eigen::Vector3d dv, dp;
};

Derivative rates(const State& s, const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel) {
  const Eigen::Quaterniond dq = s.q * Eigen::Quaterniond(0.0, 0.5 * gyro.x(), 0.5 * gyro.y(), 0.5 * gyro.z());
  return {Eigen::Vector4d(dq.w(), dq.x(), dq.y(), dq.z()), s.q * accel + kGravityW, s.v};
}

State step(const State& s, const Derivative& d, double h) {
  Eigen::Quaterniond q(s.q.w() + h * d.dq(0), s.q.x() + h * d.dq(1), s.q.y() + h * d.dq(2), s.q.z() + h * d.dq(3));
  return {q, s.v + h * d.dv, s.p + h * d.dp};
}

/// Cubic (4-point Lagrange) value half-way between samples k and k+1.
Eigen::Vector3d midpoint(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                         const Eigen::Vector3d& d) {
  return (-a + 9.0 * b + 9.0 * c - d) / 16.0;
}

TEST(ImuSynthesizer, Rk4OfNoiseFreeSamplesReproducesGroundTruth) {
  MavOptions mav;
  const Scenario scenario = generateMavScenario(mav, 10.2, 7);
  ImuSynthesisOptions options;
  options.noise.rate_hz = 200.0;
  options.add_noise = false;
  const SynthesizedImu imu = synthesizeImu(*scenario.trajectory, 0, options);
  const auto& samples = imu.samples;
  ASSERT_GE(samples.size(), 2001u);

  // Start at sample 1 (the cubic midpoint needs a sample before), run 10 s.
  const KinematicState start = scenario.trajectory->evaluate(nsToSeconds(samples[1].t_ns));
  State s{start.T_W_B.rotation(), start.v_W, start.T_W_B.translation()};
  double max_position_error = 0.0, max_rotation_error = 0.0;
  for (std::size_t k = 1; k < 2001; ++k) {
    const double h = nsToSeconds(samples[k + 1].t_ns - samples[k].t_ns);
    const Eigen::Vector3d w0 = samples[k].gyro, w1 = samples[k + 1].gyro;
    const Eigen::Vector3d a0 = samples[k].accel, a1 = samples[k + 1].accel;
    const Eigen::Vector3d wm = midpoint(samples[k - 1].gyro, w0, w1, samples[k + 2].gyro);
    const Eigen::Vector3d am = midpoint(samples[k - 1].accel, a0, a1, samples[k + 2].accel);
    const Derivative k1 = rates(s, w0, a0);
    const Derivative k2 = rates(step(s, k1, 0.5 * h), wm, am);
    const Derivative k3 = rates(step(s, k2, 0.5 * h), wm, am);
    const Derivative k4 = rates(step(s, k3, h), w1, a1);
    Derivative sum{(k1.dq + 2 * k2.dq + 2 * k3.dq + k4.dq) / 6.0, (k1.dv + 2 * k2.dv + 2 * k3.dv + k4.dv) / 6.0,
                   (k1.dp + 2 * k2.dp + 2 * k3.dp + k4.dp) / 6.0};
    s = step(s, sum, h);
    s.q.normalize();
    const KinematicState truth = scenario.trajectory->evaluate(nsToSeconds(samples[k + 1].t_ns));
    max_position_error = std::max(max_position_error, (s.p - truth.T_W_B.translation()).norm());
    max_rotation_error = std::max(max_rotation_error, so3::angle(s.q.conjugate() * truth.T_W_B.rotation()));
  }
  EXPECT_LT(max_position_error, 1e-3);
  EXPECT_LT(max_rotation_error, 1e-5);
  // The trajectory really moves (the test would be empty otherwise).
  const double travelled =
      (scenario.trajectory->evaluate(10.0).T_W_B.translation() - start.T_W_B.translation()).norm();
  EXPECT_GT(travelled, 0.5);
}

TEST(ImuSynthesizer, StaticReadingIsGravityInTheBodyFrame) {
  const Eigen::Quaterniond q = so3::expQuat(Eigen::Vector3d(0.3, -0.2, 1.0));
  const SplineTrajectory still([&] {
    return SplineTrajectory::fitFromSamples([&](double) { return SE3(q, Eigen::Vector3d(1, 2, 3)); }, 0.0, 1.0, 0.1);
  }());
  const ImuSample s = idealImuReading(still, 0.5);
  const Eigen::Vector3d expected = q.conjugate() * Eigen::Vector3d(0, 0, 9.81);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(s.accel(i), expected(i), 1e-12);
    EXPECT_NEAR(s.gyro(i), 0.0, 1e-12);
  }
}

/// Overlapping Allan variance of x (sample period dt) at cluster size m.
double allanVariance(const std::vector<double>& x, std::size_t m, double dt) {
  std::vector<double> cumulative(x.size() + 1, 0.0);
  for (std::size_t i = 0; i < x.size(); ++i) cumulative[i + 1] = cumulative[i] + x[i] * dt;
  const double tau = m * dt;
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t k = 0; k + 2 * m < cumulative.size(); ++k) {
    const double d = cumulative[k + 2 * m] - 2.0 * cumulative[k + m] + cumulative[k];
    sum += d * d;
    ++count;
  }
  return sum / (2.0 * tau * tau * count);
}

TEST(ImuSynthesizer, StaticNoiseMatchesTheConfiguredDensities) {
  const double duration = 8000.0;  // long enough for the bias walk to be measured to a few %
  const SplineTrajectory still = SplineTrajectory::fitFromSamples(
      [](double) { return SE3(so3::expQuat(Eigen::Vector3d(0.1, 0.2, 0.3)), Eigen::Vector3d::Zero()); }, 0.0,
      duration, 1.0);
  ImuSynthesisOptions options;
  options.noise.rate_hz = 50.0;
  options.seed = 42;
  const SynthesizedImu imu = synthesizeImu(still, 0, options);
  const double dt = 1.0 / options.noise.rate_hz;
  const Eigen::Vector3d g_B = still.evaluate(0.0).T_W_B.rotation().conjugate() * Eigen::Vector3d(0, 0, 9.81);

  struct Channel {
    const char* name;
    double density, walk;
    bool gyro;
  };
  for (const Channel& ch : {Channel{"gyro", options.noise.gyro_noise_density, options.noise.gyro_random_walk, true},
                            Channel{"accel", options.noise.accel_noise_density, options.noise.accel_random_walk,
                                    false}}) {
    double white = 0.0, walk = 0.0;
    for (int axis = 0; axis < 3; ++axis) {
      std::vector<double> x;
      x.reserve(imu.samples.size());
      for (const ImuSample& s : imu.samples) x.push_back(ch.gyro ? s.gyro(axis) : s.accel(axis) - g_B(axis));
      // Short clusters: white noise dominates, AVAR = N^2 / tau.
      const std::size_t m_short = 1;
      white += allanVariance(x, m_short, dt) * m_short * dt / 3.0;
      // Long clusters (20 s): the bias walk dominates, AVAR = N^2 / tau + K^2 tau / 3.
      const std::size_t m_long = 1000;
      const double tau = m_long * dt;
      walk += (allanVariance(x, m_long, dt) - ch.density * ch.density / tau) * 3.0 / tau / 3.0;
    }
    EXPECT_NEAR(std::sqrt(white), ch.density, 0.1 * ch.density) << ch.name;
    EXPECT_NEAR(std::sqrt(walk), ch.walk, 0.1 * ch.walk) << ch.name;
  }
}

}  // namespace
}  // namespace ssf::simulator
