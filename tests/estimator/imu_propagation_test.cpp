// IMU propagation: RK4 mean against closed-form motions, the transition matrix
// against numeric differentiation of the mean step, and the covariance against a
// Monte-Carlo simulation of the noise model.
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "ssf/estimator/imu_propagation.h"
#include "ssf/core/so3.h"

namespace ssf {
namespace {

constexpr TimestampNs kStep = 5'000'000;  // 200 Hz

std::vector<ImuSample> constantReadings(const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel, int count) {
  std::vector<ImuSample> samples(count);
  for (int k = 0; k < count; ++k) samples[k] = ImuSample{k * kStep, gyro, accel};
  return samples;
}

TEST(ImuPropagation, ConstantRotationRateMatchesExponential) {
  const Eigen::Vector3d w(0.3, -0.7, 1.1);
  ImuState state;
  state.q_W_B = so3::expQuat(Eigen::Vector3d(0.2, 0.1, -0.4));
  const auto samples = constantReadings(w, Eigen::Vector3d::Zero(), 201);
  const ImuState out = propagate(state, samples, 200 * kStep, ImuNoise{});
  const Eigen::Quaterniond expected = state.q_W_B * so3::expQuat(w * 1.0);
  EXPECT_LT(so3::angle(expected.conjugate() * out.q_W_B), 1e-10);
  EXPECT_EQ(out.t_ns, 200 * kStep);
}

TEST(ImuPropagation, FreeFallIsAParabola) {
  ImuState state;
  state.v_W = Eigen::Vector3d(1.0, -2.0, 3.0);
  state.p_W_B = Eigen::Vector3d(0.5, 0.25, 10.0);
  const auto samples = constantReadings(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 401);  // a_B = 0
  const ImuState out = propagate(state, samples, 400 * kStep, ImuNoise{});
  const double t = 2.0;
  const Eigen::Vector3d p = state.p_W_B + state.v_W * t + 0.5 * kGravityW * t * t;
  EXPECT_LT((out.p_W_B - p).norm(), 1e-9);
  EXPECT_LT((out.v_W - (state.v_W + kGravityW * t)).norm(), 1e-9);
}

// A body moving on a circle of radius r at rate w, x_B along the velocity:
// p = r (cos wt, sin wt, 0), yaw = wt + pi/2. The IMU reads omega_B = (0, 0, w)
// and the specific force a_B = R^T (p'' - g).
TEST(ImuPropagation, CircularMotionTracksClosedForm) {
  const double r = 3.0, w = 0.8;
  auto truth = [&](double t) {
    ImuState s;
    s.t_ns = secondsToNs(t);
    s.p_W_B = Eigen::Vector3d(r * std::cos(w * t), r * std::sin(w * t), 0.0);
    s.v_W = Eigen::Vector3d(-r * w * std::sin(w * t), r * w * std::cos(w * t), 0.0);
    s.q_W_B = so3::expQuat(Eigen::Vector3d(0.0, 0.0, w * t + M_PI / 2));
    return s;
  };
  std::vector<ImuSample> samples;
  for (int k = 0; k <= 2000; ++k) {
    const double t = nsToSeconds(k * kStep);
    const ImuState s = truth(t);
    const Eigen::Vector3d acc_W(-r * w * w * std::cos(w * t), -r * w * w * std::sin(w * t), 0.0);
    samples.push_back(ImuSample{k * kStep, Eigen::Vector3d(0.0, 0.0, w), s.q_W_B.conjugate() * (acc_W - kGravityW)});
  }
  const ImuState start = truth(0.0);
  const ImuState out = propagate(start, samples, 2000 * kStep, ImuNoise{});
  const ImuState expected = truth(10.0);
  // Linear interpolation of a rotating specific force errs by ~ (w dt)^2/8 |a|
  // per step; over 10 s that stays well below a millimetre.
  EXPECT_LT((out.p_W_B - expected.p_W_B).norm(), 1e-3);
  EXPECT_LT((out.v_W - expected.v_W).norm(), 2e-4);
  EXPECT_LT(so3::angle(expected.q_W_B.conjugate() * out.q_W_B), 1e-9);
}

TEST(ImuPropagation, TransitionMatchesNumericDifferentiation) {
  ImuState state;
  state.q_W_B = so3::expQuat(Eigen::Vector3d(0.3, -0.2, 0.9));
  state.p_W_B = Eigen::Vector3d(1.0, 2.0, 3.0);
  state.v_W = Eigen::Vector3d(0.5, -1.0, 0.2);
  state.gyro_bias = Eigen::Vector3d(0.01, -0.02, 0.005);
  state.accel_bias = Eigen::Vector3d(0.1, 0.05, -0.08);
  const ImuSample a{0, Eigen::Vector3d(0.4, -0.3, 1.0), Eigen::Vector3d(1.0, 0.5, 9.7)};
  const ImuSample b{kStep, Eigen::Vector3d(0.5, -0.2, 0.9), Eigen::Vector3d(1.2, 0.3, 9.9)};
  ImuStepJacobians jac;
  const ImuState nominal = propagateStep(state, a, b, ImuNoise{}, &jac);

  const double eps = 1e-6;
  for (int i = 0; i < kImuErrorDim; ++i) {
    ImuErrorVector dx = ImuErrorVector::Zero();
    dx[i] = eps;
    const ImuState plus = propagateStep(boxPlus(state, dx), a, b, ImuNoise{});
    const ImuState minus = propagateStep(boxPlus(state, -dx), a, b, ImuNoise{});
    const ImuErrorVector column = (boxMinus(plus, nominal) - boxMinus(minus, nominal)) / (2 * eps);
    for (int r = 0; r < kImuErrorDim; ++r) {
      // RK4 on the variational equation: exact to O(dt^5); central differences ~1e-10.
      EXPECT_NEAR(jac.Phi(r, i), column[r], 1e-8) << "Phi(" << r << ", " << i << ")";
    }
  }
}

TEST(ImuPropagation, RejectsSamplesThatDoNotCoverTheInterval) {
  const auto samples = constantReadings(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 10);
  ImuState state;
  EXPECT_THROW(propagate(state, samples, 20 * kStep, ImuNoise{}), std::invalid_argument);
  state.t_ns = -1;
  EXPECT_THROW(propagate(state, samples, 5 * kStep, ImuNoise{}), std::invalid_argument);
}

TEST(ImuPropagation, PartialIntervalsAtBothEndsInterpolateReadings) {
  // Readings linear in time: splitting the interval at a non-sample time must give
  // the same result as one pass, to RK4 accuracy.
  std::vector<ImuSample> samples;
  for (int k = 0; k <= 100; ++k) {
    const double t = nsToSeconds(k * kStep);
    samples.push_back(ImuSample{k * kStep, Eigen::Vector3d(0.1 + t, -0.2, 0.3 * t), Eigen::Vector3d(t, 0.2, 9.81)});
  }
  ImuState start;
  start.t_ns = 2 * kStep + 1'234'567;
  const TimestampNs middle = 50 * kStep + 2'500'000, end = 90 * kStep + 777;
  const ImuState once = propagate(start, samples, end, ImuNoise{});
  const ImuState twice = propagate(propagate(start, samples, middle, ImuNoise{}), samples, end, ImuNoise{});
  EXPECT_EQ(once.t_ns, end);
  EXPECT_LT((once.p_W_B - twice.p_W_B).norm(), 1e-9);
  EXPECT_LT(so3::angle(once.q_W_B.conjugate() * twice.q_W_B), 1e-10);
}

// Monte Carlo: estimate (zero biases, noisy readings) minus truth (true biases
// drifting by their random walk) has the covariance propagate() predicts.
TEST(ImuPropagation, CovarianceMatchesMonteCarlo) {
  ImuNoise noise;
  noise.gyro_noise_density = 0.01;
  noise.accel_noise_density = 0.1;
  noise.gyro_random_walk = 0.002;
  noise.accel_random_walk = 0.02;
  const int steps = 200;  // 1 s
  const double dt = nsToSeconds(kStep);
  const Eigen::Vector3d w_true(0.2, -0.4, 0.6);
  const Eigen::Vector3d f_true(0.3, 0.1, 9.81);

  ImuState start;
  ImuCovariance P = ImuCovariance::Zero();
  const auto clean = constantReadings(w_true, f_true, steps + 1);
  propagate(start, clean, steps * kStep, noise, &P);

  std::mt19937 rng(7);
  std::normal_distribution<double> gauss;
  auto randn3 = [&]() { return Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)); };
  const int runs = 600;
  std::vector<ImuErrorVector> errors;
  for (int run = 0; run < runs; ++run) {
    Eigen::Vector3d bg = Eigen::Vector3d::Zero(), ba = Eigen::Vector3d::Zero();
    std::vector<ImuSample> measured(steps + 1), truth_readings(steps + 1);
    for (int k = 0; k <= steps; ++k) {
      measured[k] = ImuSample{k * kStep, w_true + bg + noise.gyroNoiseStd(dt) * randn3(),
                              f_true + ba + noise.accelNoiseStd(dt) * randn3()};
      truth_readings[k] = ImuSample{k * kStep, w_true + bg, f_true + ba};
      bg += noise.gyroBiasStepStd(dt) * randn3();
      ba += noise.accelBiasStepStd(dt) * randn3();
    }
    // Truth: the true biases, known exactly, removed from noise-free readings.
    // Bias drift is piecewise constant here, so rebuild the truth with per-step biases.
    ImuState truth = start;
    for (int k = 0; k < steps; ++k) {
      ImuState step_start = truth;
      step_start.gyro_bias = truth_readings[k].gyro - w_true;
      step_start.accel_bias = truth_readings[k].accel - f_true;
      ImuSample a = truth_readings[k], b = truth_readings[k + 1];
      b.gyro = w_true + step_start.gyro_bias;  // same bias over the step
      b.accel = f_true + step_start.accel_bias;
      truth = propagateStep(step_start, a, b, noise);
    }
    truth.gyro_bias = truth_readings[steps].gyro - w_true;
    truth.accel_bias = truth_readings[steps].accel - f_true;
    const ImuState estimate = propagate(start, measured, steps * kStep, noise);
    errors.push_back(boxMinus(truth, estimate));
  }
  ImuCovariance sample = ImuCovariance::Zero();
  for (const auto& e : errors) sample += e * e.transpose();
  sample /= runs;
  // Variance estimates from 600 runs carry ~6 % standard error; allow 20 %.
  for (int i = 0; i < kImuErrorDim; ++i) {
    EXPECT_NEAR(sample(i, i) / P(i, i), 1.0, 0.2) << "diagonal " << i << ": sample " << sample(i, i) << " predicted "
                                                   << P(i, i);
  }
  // The rotation-velocity coupling through gravity shows as a strong correlation.
  const int v = ImuErrorIndex::kVelocity, th = ImuErrorIndex::kTheta;
  const double predicted = P(v, th + 1) / std::sqrt(P(v, v) * P(th + 1, th + 1));
  const double observed = sample(v, th + 1) / std::sqrt(sample(v, v) * sample(th + 1, th + 1));
  EXPECT_NEAR(observed, predicted, 0.12);
}

}  // namespace
}  // namespace ssf
