// IMU preintegration on synthetic readings: the midpoint integrator against the closed
// form of a constant-rate motion, the bias Jacobians against numeric differentiation of
// re-integration, the first-order bias correction against re-integration (error second
// order in the bias change), and the 15x15 covariance against a Monte-Carlo simulation
// of the discrete noise model.
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "numeric_diff.h"
#include "ssf/estimator/optimizer/imu_preintegration.h"
#include "ssf/core/so3.h"

namespace ssf::optimizer {
namespace {

using Vec3 = Eigen::Vector3d;
constexpr double kDt = 0.005;  // 200 Hz

struct Reading {
  Vec3 gyro, accel;
};

// Smoothly varying readings of an agile flight: |ω| up to ~1.5 rad/s, specific force
// around gravity's 9.81 m/s^2 plus a few m/s^2.
std::vector<Reading> agileReadings(int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * M_PI);
  const Vec3 p1(phase(rng), phase(rng), phase(rng)), p2(phase(rng), phase(rng), phase(rng));
  std::vector<Reading> out(count);
  for (int k = 0; k < count; ++k) {
    const double t = k * kDt;
    for (int a = 0; a < 3; ++a) {
      out[k].gyro(a) = 0.8 * std::sin(1.3 * t * (a + 1) + p1(a));
      out[k].accel(a) = 2.0 * std::cos(0.9 * t * (a + 1) + p2(a));
    }
    out[k].accel.z() += 9.81;
  }
  return out;
}

ImuPreintegration integrateAll(const std::vector<Reading>& readings, const Vec3& bg, const Vec3& ba,
                               const ImuNoise& noise = ImuNoise{}) {
  ImuPreintegration pre(bg, ba, noise);
  for (const Reading& r : readings) pre.integrate(kDt, r.gyro, r.accel);
  return pre;
}

// Constant ω and a_B: ΔR = Exp(ωT) and Δv = ∫ Exp(ωτ) a dτ = T Jl(ωT) a in closed form;
// Δp = ∫0^T (T-τ) Exp(ωτ) a dτ by fine quadrature (independent of the integrator).
TEST(ImuPreintegration, ConstantRateMatchesClosedForm) {
  const Vec3 w(0.4, -0.9, 1.2), a(0.5, -1.0, 9.81);
  const Vec3 bg(0.01, -0.02, 0.005), ba(0.1, 0.05, -0.2);
  const int n = 400;  // 2 s
  ImuPreintegration pre(bg, ba, ImuNoise{});
  for (int k = 0; k < n; ++k) pre.integrate(kDt, w + bg, a + ba);
  const double T = n * kDt;
  EXPECT_NEAR(pre.deltaTime(), T, 1e-12);
  EXPECT_LT(so3::angle(so3::expQuat(w * T).conjugate() * pre.deltaRotation()), 1e-12);
  const Vec3 v_expected = T * so3::leftJacobian(w * T) * a;
  Vec3 p_expected = Vec3::Zero();
  const int fine = 200000;
  for (int s = 0; s < fine; ++s) {
    const double tau = (s + 0.5) * T / fine;
    p_expected += (T - tau) * (so3::exp(w * tau) * a) * (T / fine);
  }
  // Midpoint rule: Jl(θ) - Exp(θ/2) = [θ]x²/24 + …, a velocity error per step of
  // dt|θ|²|a|/24 ≈ 1.3e-7 m/s here, at most 5.4e-5 m/s over 400 steps (Euler's first-order
  // term would be dt|θ||a|/2 ≈ 2e-4 m/s per step); position adds ½dt²|θ||a|/6 per step.
  // Both stay under 2% of the white-noise σ over 2 s (2.8e-3 m/s, 2.3e-3 m).
  EXPECT_LT((pre.deltaVelocity() - v_expected).norm(), 5.4e-5);
  EXPECT_LT((pre.deltaPosition() - p_expected).norm(), 5.4e-5);
}

TEST(ImuPreintegration, RejectsBadSteps) {
  ImuPreintegration pre(Vec3::Zero(), Vec3::Zero(), ImuNoise{});
  EXPECT_THROW(pre.integrate(0.0, Vec3::Zero(), Vec3::Zero()), std::invalid_argument);
  EXPECT_THROW(pre.integrate(-1e-3, Vec3::Zero(), Vec3::Zero()), std::invalid_argument);
  EXPECT_THROW(pre.integrate(std::nan(""), Vec3::Zero(), Vec3::Zero()), std::invalid_argument);
  EXPECT_THROW(pre.sqrtInformation(), std::logic_error);
}

// d(delta)/d(bias) by central differences of a full re-integration at b̄ ± h e_j.
TEST(ImuPreintegration, BiasJacobiansMatchNumericReintegration) {
  const auto readings = agileReadings(300, 7);
  const Vec3 bg(0.02, -0.01, 0.03), ba(-0.1, 0.2, 0.05);
  const ImuPreintegration pre = integrateAll(readings, bg, ba);
  using V6 = Eigen::Matrix<double, 6, 1>;
  V6 b0;
  b0 << bg, ba;
  const auto deltas = [&](const V6& b) {
    const ImuPreintegration p = integrateAll(readings, b.head<3>(), b.tail<3>());
    Eigen::Matrix<double, 9, 1> d;
    d << so3::log(pre.deltaRotation().conjugate() * p.deltaRotation()), p.deltaVelocity(), p.deltaPosition();
    return d;
  };
  const Eigen::Matrix<double, 9, 6> J = test::centralDifference<9, 6>(deltas, b0, 1e-5);
  SSF_EXPECT_MATRIX_NEAR(pre.dRotation_dGyroBias(), (J.block<3, 3>(0, 0)), 1e-7);
  SSF_EXPECT_MATRIX_NEAR((J.block<3, 3>(0, 3)), Eigen::Matrix3d::Zero(), 1e-9);
  SSF_EXPECT_MATRIX_NEAR(pre.dVelocity_dGyroBias(), (J.block<3, 3>(3, 0)), 1e-6);
  SSF_EXPECT_MATRIX_NEAR(pre.dVelocity_dAccelBias(), (J.block<3, 3>(3, 3)), 1e-7);
  SSF_EXPECT_MATRIX_NEAR(pre.dPosition_dGyroBias(), (J.block<3, 3>(6, 0)), 1e-6);
  SSF_EXPECT_MATRIX_NEAR(pre.dPosition_dAccelBias(), (J.block<3, 3>(6, 3)), 1e-7);
}

// The first-order correction differs from re-integration by O(|δb|²): halving δb must
// divide the error by ~4, and for a small change it is far below the noise.
TEST(ImuPreintegration, FirstOrderCorrectionAgreesWithRepropagation) {
  const auto readings = agileReadings(400, 11);  // 2 s
  const Vec3 bg(0.01, 0.0, -0.01), ba(0.05, -0.05, 0.1);
  ImuPreintegration pre = integrateAll(readings, bg, ba);
  const Vec3 dbg(0.004, -0.003, 0.002), dba(0.03, 0.02, -0.04);  // ~0.3°/s, 0.05 m/s^2
  double previous_error[3] = {0, 0, 0};
  for (double scale : {1.0, 0.5}) {
    const Vec3 bg2 = bg + scale * dbg, ba2 = ba + scale * dba;
    ImuPreintegration re = pre;
    re.repropagate(bg2, ba2);
    EXPECT_EQ(re.linearizationGyroBias(), bg2);
    const double e_rot = so3::angle(re.deltaRotation().conjugate() * pre.correctedDeltaRotation(bg2));
    const double e_vel = (re.deltaVelocity() - pre.correctedDeltaVelocity(bg2, ba2)).norm();
    const double e_pos = (re.deltaPosition() - pre.correctedDeltaPosition(bg2, ba2)).norm();
    if (scale == 1.0) {
      // Second-order terms: |δbg|T ≈ 0.011 rad of rotation error times Δv/Δp of ~10 m/s
      // and its products with δba T: ~1e-3 m/s at most. The noise over 2 s is
      // σ_θ ≈ 2.4e-4 rad, σ_v ≈ 2.8e-3 m/s, σ_p ≈ 2.3e-3 m: the bounds are < 0.4 σ.
      EXPECT_LT(e_rot, 2e-5);
      EXPECT_LT(e_vel, 1e-3);
      EXPECT_LT(e_pos, 1e-3);
    } else {
      EXPECT_NEAR(previous_error[0] / e_rot, 4.0, 0.5);
      EXPECT_NEAR(previous_error[1] / e_vel, 4.0, 0.5);
      EXPECT_NEAR(previous_error[2] / e_pos, 4.0, 0.5);
    }
    previous_error[0] = e_rot;
    previous_error[1] = e_vel;
    previous_error[2] = e_pos;
  }
  // Repropagating back restores the original deltas.
  ImuPreintegration back = pre;
  back.repropagate(bg + dbg, ba + dba);
  back.repropagate(bg, ba);
  EXPECT_LT(so3::angle(back.deltaRotation().conjugate() * pre.deltaRotation()), 1e-14);
  EXPECT_LT((back.deltaPosition() - pre.deltaPosition()).norm(), 1e-14);
  EXPECT_TRUE(pre.biasChangeExceeds(bg + Vec3(0.02, 0, 0), ba));
  EXPECT_FALSE(pre.biasChangeExceeds(bg + dbg, ba + dba));
}

// Readings corrupted by the discrete noise model (white σ/√dt per step, bias random
// walk σ_b √dt per step): the sample covariance of [δθ, δv, δp, δbg, δba] over 1500
// runs matches the propagated one. A variance estimate from N runs has a relative
// standard deviation √(2/N) = 3.7%; the bound 15% is 4 of those.
TEST(ImuPreintegration, CovarianceMatchesMonteCarlo) {
  const auto readings = agileReadings(200, 3);  // 1 s
  ImuNoise noise;
  noise.accel_random_walk = 0.03;  // 10x EuRoC's, so the bias-walk coupling is visible
  noise.gyro_random_walk = 2e-3;
  const ImuPreintegration nominal = integrateAll(readings, Vec3::Zero(), Vec3::Zero(), noise);
  const PreintegrationCovariance& P = nominal.covariance();

  std::mt19937 rng(42);
  std::normal_distribution<double> n01(0.0, 1.0);
  const auto randn = [&] { return Vec3(n01(rng), n01(rng), n01(rng)); };
  const int runs = 1500;
  std::vector<Eigen::Matrix<double, 15, 1>> errors;
  Eigen::Matrix<double, 15, 1> mean = Eigen::Matrix<double, 15, 1>::Zero();
  for (int run = 0; run < runs; ++run) {
    ImuPreintegration noisy(Vec3::Zero(), Vec3::Zero(), noise);
    Vec3 bg = Vec3::Zero(), ba = Vec3::Zero();
    for (const Reading& r : readings) {
      noisy.integrate(kDt, r.gyro + bg + noise.gyroNoiseStd(kDt) * randn(),
                      r.accel + ba + noise.accelNoiseStd(kDt) * randn());
      bg += noise.gyroBiasStepStd(kDt) * randn();
      ba += noise.accelBiasStepStd(kDt) * randn();
    }
    // Error of the noise-free deltas w.r.t. the noisy ones, in the header's convention
    // (true = measured ⊕ error); the bias rows are the walk's end values (a reading is
    // true + bias + noise, so the walk enters with the sign of δb). This is the
    // ImuFactor residual at the true states.
    Eigen::Matrix<double, 15, 1> e;
    e << so3::log(noisy.deltaRotation().conjugate() * nominal.deltaRotation()),
        nominal.deltaVelocity() - noisy.deltaVelocity(), nominal.deltaPosition() - noisy.deltaPosition(), bg, ba;
    errors.push_back(e);
    mean += e / runs;
  }
  PreintegrationCovariance sample = PreintegrationCovariance::Zero();
  for (const auto& e : errors) sample += (e - mean) * (e - mean).transpose() / (runs - 1);
  for (int i = 0; i < 15; ++i) {
    EXPECT_NEAR(sample(i, i) / P(i, i), 1.0, 0.15) << "diagonal " << i;
  }
  // Correlations that the model predicts to be strong (|ρ| > 0.5) are reproduced to 0.1
  // (the standard deviation of a sample correlation is (1-ρ²)/√N < 0.02).
  int strong = 0;
  for (int i = 0; i < 15; ++i)
    for (int j = 0; j < i; ++j) {
      const double rho = P(i, j) / std::sqrt(P(i, i) * P(j, j));
      if (std::abs(rho) < 0.5) continue;
      ++strong;
      EXPECT_NEAR(sample(i, j) / std::sqrt(sample(i, i) * sample(j, j)), rho, 0.1) << i << "," << j;
    }
  EXPECT_GE(strong, 6);  // at least δv-δp and δv/δp-δba per axis
}

TEST(ImuPreintegration, IntegrateRangeInterpolatesTheEnds) {
  // Readings linear in time: the trapezoid of each interval is exact, so integrating
  // [t0, t1] at odd times equals integrating the analytic readings finely.
  std::vector<ImuSample> samples;
  for (int k = 0; k <= 100; ++k) {
    const double t = k * kDt;
    samples.push_back(ImuSample{secondsToNs(t), Vec3(0.1 + 0.5 * t, -0.2, 0.3 * t), Vec3(0.2 * t, 1.0, 9.81 - t)});
  }
  const TimestampNs t0 = 12'345'678, t1 = 401'234'567;  // between samples
  ImuPreintegration range(Vec3::Zero(), Vec3::Zero(), ImuNoise{});
  integrateRange(range, samples, t0, t1);
  EXPECT_NEAR(range.deltaTime(), nsToSeconds(t1 - t0), 1e-12);
  EXPECT_EQ(range.stepCount(), 79u);  // 78 samples strictly inside, plus one

  ImuPreintegration fine(Vec3::Zero(), Vec3::Zero(), ImuNoise{});
  const int n = 20000;
  const double T = nsToSeconds(t1 - t0), h = T / n;
  for (int s = 0; s < n; ++s) {
    const double t = nsToSeconds(t0) + (s + 0.5) * h;
    fine.integrate(h, Vec3(0.1 + 0.5 * t, -0.2, 0.3 * t), Vec3(0.2 * t, 1.0, 9.81 - t));
  }
  EXPECT_LT(so3::angle(fine.deltaRotation().conjugate() * range.deltaRotation()), 1e-6);
  EXPECT_LT((fine.deltaVelocity() - range.deltaVelocity()).norm(), 1e-5);
  EXPECT_LT((fine.deltaPosition() - range.deltaPosition()).norm(), 1e-5);

  // Ends on samples exactly, and bad ranges.
  ImuPreintegration exact(Vec3::Zero(), Vec3::Zero(), ImuNoise{});
  integrateRange(exact, samples, samples[10].t_ns, samples[30].t_ns);
  EXPECT_EQ(exact.stepCount(), 20u);
  ImuPreintegration bad(Vec3::Zero(), Vec3::Zero(), ImuNoise{});
  EXPECT_THROW(integrateRange(bad, samples, t1, t0), std::invalid_argument);
  EXPECT_THROW(integrateRange(bad, samples, -1, t1), std::invalid_argument);
  EXPECT_THROW(integrateRange(bad, samples, t0, samples.back().t_ns + 1), std::invalid_argument);
}

TEST(ImuPreintegration, SqrtInformationWhitensTheCovariance) {
  const ImuPreintegration pre = integrateAll(agileReadings(100, 5), Vec3::Zero(), Vec3::Zero());
  const PreintegrationCovariance S = pre.sqrtInformation();
  const PreintegrationCovariance I = S * pre.covariance() * S.transpose();
  // S Σ Sᵀ = I up to the 1e-9 relative diagonal jitter.
  SSF_EXPECT_MATRIX_NEAR(I, PreintegrationCovariance::Identity(), 1e-6);
  // A single step is exactly singular (δp = δv dt/2) and still factorable.
  ImuPreintegration one(Vec3::Zero(), Vec3::Zero(), ImuNoise{});
  one.integrate(kDt, Vec3(0.1, 0.2, 0.3), Vec3(0, 0, 9.81));
  EXPECT_TRUE(one.sqrtInformation().allFinite());
}

}  // namespace
}  // namespace ssf::optimizer
