// MSCKF update pieces: measurement Jacobians (clone pose, landmark, extrinsic) and the
// cloning Jacobian of the time offset against numeric differences; left-nullspace
// projection; measurement compression; chi-square quantiles; the EKF update against
// the information-form solution of a linear-Gaussian problem.
#include <random>

#include <gtest/gtest.h>

#include "numeric_diff.h"
#include "ssf/estimator/imu_propagation.h"
#include "ssf/core/chi_square.h"
#include "ssf/estimator/msckf_update.h"
#include "ssf/core/so3.h"

namespace ssf {
namespace {

using Vec3 = Eigen::Vector3d;
using test::centralDifference;

SE3 perturbRight(const SE3& T, const Vec3& dtheta, const Vec3& dp) {
  return SE3(T.rotation() * so3::expQuat(dtheta), T.translation() + dp);
}

struct Scene {
  SE3 T_W_B{so3::expQuat(Vec3(0.3, -0.2, 1.1)), Vec3(1.0, -2.0, 1.5)};
  SE3 T_B_C{so3::expQuat(Vec3(-1.2, 0.1, -1.5)), Vec3(0.05, -0.02, 0.01)};
  Vec3 p_W() const { return T_W_B * (T_B_C * Vec3(0.4, -0.3, 4.0)); }
};

TEST(MsckfMeasurement, ProjectionJacobiansMatchNumericDifferences) {
  const Scene s;
  const Vec3 p_W = s.p_W();
  ProjectionJacobians J;
  Eigen::Vector2d xy;
  ASSERT_TRUE(projectPoint(s.T_W_B, s.T_B_C, p_W, &xy, &J));
  auto h = [&](const SE3& T_W_B, const SE3& T_B_C, const Vec3& p) {
    Eigen::Vector2d out;
    EXPECT_TRUE(projectPoint(T_W_B, T_B_C, p, &out));
    return out;
  };
  const Vec3 zero = Vec3::Zero();
  constexpr double kStep = 1e-6, kTol = 1e-7;
  SSF_EXPECT_MATRIX_NEAR(J.d_theta_clone, (centralDifference<2, 3>([&](const Vec3& d) { return h(perturbRight(s.T_W_B, d, zero), s.T_B_C, p_W); }, zero, kStep)), kTol);
  SSF_EXPECT_MATRIX_NEAR(J.d_p_clone, (centralDifference<2, 3>([&](const Vec3& d) { return h(perturbRight(s.T_W_B, zero, d), s.T_B_C, p_W); }, zero, kStep)), kTol);
  SSF_EXPECT_MATRIX_NEAR(J.d_point, (centralDifference<2, 3>([&](const Vec3& d) { return h(s.T_W_B, s.T_B_C, p_W + d); }, zero, kStep)), kTol);
  SSF_EXPECT_MATRIX_NEAR(J.d_theta_extrinsic, (centralDifference<2, 3>([&](const Vec3& d) { return h(s.T_W_B, perturbRight(s.T_B_C, d, zero), p_W); }, zero, kStep)), kTol);
  SSF_EXPECT_MATRIX_NEAR(J.d_p_extrinsic, (centralDifference<2, 3>([&](const Vec3& d) { return h(s.T_W_B, perturbRight(s.T_B_C, zero, d), p_W); }, zero, kStep)), kTol);
  EXPECT_FALSE(projectPoint(s.T_W_B, s.T_B_C, s.T_W_B * (s.T_B_C * Vec3(0.0, 0.0, -2.0)), &xy));
}

// A state with extrinsic, td and three clones; the stacked feature Jacobian must be the
// derivative of the predicted measurements with respect to the whole error state
// (through MsckfState::correct, so the layout and retraction are checked too).
TEST(MsckfMeasurement, FeatureJacobianMatchesStateRetraction) {
  MsckfOptions options;
  options.estimate_extrinsic = true;
  options.estimate_time_offset = true;
  options.T_B_C = Scene{}.T_B_C;
  ImuState imu;
  imu.q_W_B = so3::expQuat(Vec3(0.3, -0.2, 1.1));
  imu.p_W_B = Vec3(1.0, -2.0, 1.5);
  imu.v_W = Vec3(0.5, 0.2, -0.1);
  MsckfState state(imu, options);
  FeatureTrack track;
  for (int i = 0; i < 3; ++i) {
    state.imu.p_W_B += Vec3(0.2, 0.05 * i, -0.03);
    state.imu.q_W_B = state.imu.q_W_B * so3::expQuat(Vec3(0.02, -0.03, 0.05));
    state.augmentClone(100 + i, Vec3(0.1, 0.2, 0.3));
  }
  const Vec3 p_W = state.imu.pose() * (state.T_B_C * Vec3(0.3, 0.2, 5.0));
  for (int i = 0; i < 3; ++i) track.observations[100 + i] = Eigen::Vector2d(0.01 * i, -0.02);
  FeatureJacobian J;
  ASSERT_TRUE(featureJacobian(state, track, p_W, /*first_estimate=*/false, &J));
  ASSERT_EQ(J.H_x.rows(), 6);
  ASSERT_EQ(J.H_x.cols(), state.dim());
  auto predicted = [&](const MsckfState& s, const Vec3& p) {
    FeatureJacobian out;
    EXPECT_TRUE(featureJacobian(s, track, p, false, &out));
    return Eigen::VectorXd(-out.r);  // r = z - h, z fixed
  };
  constexpr double kStep = 1e-6;
  for (int col = 0; col < state.dim(); ++col) {
    MsckfState plus = state, minus = state;
    Eigen::VectorXd dx = Eigen::VectorXd::Zero(state.dim());
    dx(col) = kStep;
    plus.correct(dx);
    minus.correct(-dx);
    const Eigen::VectorXd numeric = (predicted(plus, p_W) - predicted(minus, p_W)) / (2.0 * kStep);
    for (int row = 0; row < 6; ++row) EXPECT_NEAR(J.H_x(row, col), numeric(row), 1e-6) << "row " << row << " col " << col;
  }
  for (int col = 0; col < 3; ++col) {
    const Vec3 d = Vec3::Unit(col) * kStep;
    const Eigen::VectorXd numeric = (predicted(state, p_W + d) - predicted(state, p_W - d)) / (2.0 * kStep);
    for (int row = 0; row < 6; ++row) EXPECT_NEAR(J.H_f(row, col), numeric(row), 1e-6);
  }
  // With FEJ the Jacobian is evaluated at the first estimates, the residual is not.
  MsckfState moved = state;
  Eigen::VectorXd dx = Eigen::VectorXd::Zero(state.dim());
  dx.tail(6).setConstant(0.01);
  moved.correct(dx);
  FeatureJacobian fej, current;
  ASSERT_TRUE(featureJacobian(moved, track, p_W, true, &fej));
  ASSERT_TRUE(featureJacobian(moved, track, p_W, false, &current));
  SSF_EXPECT_MATRIX_NEAR(fej.r, current.r, 0.0);
  SSF_EXPECT_MATRIX_NEAR(fej.H_x, J.H_x, 1e-12);
  EXPECT_GT((fej.H_x - current.H_x).norm(), 1e-4);
}

// The time offset enters through cloning: the clone is the pose at t_cam + td, so
// d clone / d td = [omega_B; v_W]. Checked by re-propagating to t + td +- h.
TEST(MsckfCloning, TimeOffsetJacobianMatchesRepropagation) {
  ImuNoise noise;
  std::vector<ImuSample> samples;
  for (int k = 0; k <= 40; ++k) {
    const double t = k * 0.005;
    samples.push_back({secondsToNs(t), Vec3(0.3 + t, -0.5, 0.8 * std::cos(t)), Vec3(0.5, 1.0 - t, 9.5)});
  }
  ImuState start;
  start.v_W = Vec3(1.0, -0.5, 0.2);
  start.q_W_B = so3::expQuat(Vec3(0.1, 0.2, 0.3));
  const TimestampNs t_clone = secondsToNs(0.1);
  const ImuState at = propagate(start, samples, t_clone, noise);
  MsckfOptions options;
  options.estimate_time_offset = true;
  MsckfState state(at, options);
  const ImuSample reading = interpolateImu(samples[20], samples[21], t_clone);
  state.augmentClone(0, reading.gyro - at.gyro_bias);
  const int td = state.timeOffsetIndex();
  const double var_td = state.P(td, td);
  // Cross-covariance clone/td = J P_td,td, so J = P(clone, td) / P(td, td).
  const Eigen::Matrix<double, 6, 1> J = state.P.block<6, 1>(state.cloneIndex(0), td) / var_td;
  const double h = 1e-4;  // [s]
  const ImuState plus = propagate(start, samples, t_clone + secondsToNs(h), noise);
  const ImuState minus = propagate(start, samples, t_clone - secondsToNs(h), noise);
  const Vec3 dtheta = so3::log(minus.q_W_B.conjugate() * plus.q_W_B) / (2.0 * h);
  const Vec3 dp = (plus.p_W_B - minus.p_W_B) / (2.0 * h);
  // In at's body frame (right error): Log(R^T R(t+h)) / h ~ omega_B.
  SSF_EXPECT_MATRIX_NEAR(J.head<3>(), dtheta, 1e-6);
  SSF_EXPECT_MATRIX_NEAR(J.tail<3>(), dp, 1e-6);
}

TEST(MsckfNullspace, ProjectionAnnihilatesFeatureJacobianAndStaysOrthonormal) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int views : {2, 3, 7, 11}) {
    const int rows = 2 * views;
    Eigen::MatrixXd H_f(rows, 3);
    for (int i = 0; i < H_f.size(); ++i) H_f(i) = normal(rng);
    // Apply to the identity to read off N^T explicitly.
    Eigen::MatrixXd Nt = Eigen::MatrixXd::Identity(rows, rows);
    Eigen::VectorXd r = Eigen::VectorXd::Zero(rows);
    Eigen::MatrixXd H_f_copy = H_f;
    projectLeftNullspace(H_f_copy, Nt, r);
    ASSERT_EQ(Nt.rows(), rows - 3);
    ASSERT_EQ(Nt.cols(), rows);
    SSF_EXPECT_MATRIX_NEAR(Nt * H_f, Eigen::MatrixXd::Zero(rows - 3, 3), 1e-12);
    // N^T (sigma^2 I) N = sigma^2 I: white noise stays white after projection.
    SSF_EXPECT_MATRIX_NEAR(Nt * Nt.transpose(), Eigen::MatrixXd::Identity(rows - 3, rows - 3), 1e-12);
  }
}

TEST(MsckfCompression, QrKeepsInformationAndResidualNorm) {
  std::mt19937_64 rng(9);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd H(40, 12);
  Eigen::VectorXd r(40);
  for (int i = 0; i < H.size(); ++i) H(i) = normal(rng);
  for (int i = 0; i < r.size(); ++i) r(i) = normal(rng);
  const Eigen::MatrixXd info = H.transpose() * H;
  const Eigen::VectorXd projected = H.transpose() * r;
  Eigen::MatrixXd Hc = H;
  Eigen::VectorXd rc = r;
  compressMeasurement(Hc, rc);
  ASSERT_EQ(Hc.rows(), 12);
  SSF_EXPECT_MATRIX_NEAR(Hc.transpose() * Hc, info, 1e-10);
  SSF_EXPECT_MATRIX_NEAR(Hc.transpose() * rc, projected, 1e-10);
  // Fewer rows than columns: untouched.
  Eigen::MatrixXd small = H.topRows(5);
  Eigen::VectorXd rsmall = r.head(5);
  compressMeasurement(small, rsmall);
  EXPECT_EQ(small.rows(), 5);
}

TEST(MsckfChiSquare, QuantilesMatchTables) {
  // Reference values: standard chi-square tables (e.g. NIST/SEMATECH e-Handbook 1.3.6.7.4).
  EXPECT_NEAR(chiSquareQuantile(0.95, 1), 3.841458820694124, 1e-9);
  EXPECT_NEAR(chiSquareQuantile(0.95, 2), 5.991464547107979, 1e-9);
  EXPECT_NEAR(chiSquareQuantile(0.95, 10), 18.307038053275146, 1e-9);
  EXPECT_NEAR(chiSquareQuantile(0.95, 19), 30.143527205646159, 1e-9);
  EXPECT_NEAR(chiSquareQuantile(0.025, 120), 91.57264, 1e-4);
  EXPECT_NEAR(chiSquareQuantile(0.975, 120), 152.21140, 1e-4);
  EXPECT_NEAR(chiSquareCdf(chiSquareQuantile(0.3, 57), 57), 0.3, 1e-12);
  ChiSquareGate gate(0.95);
  EXPECT_DOUBLE_EQ(gate.threshold(2), chiSquareQuantile(0.95, 2));
}

// Measuring the IMU position directly (a linear problem): the EKF update must equal
// the information-form posterior P+ = (P^-1 + H^T H / s2)^-1, x+ = x + P+ H^T r / s2.
TEST(MsckfEkfUpdate, MatchesInformationFormOnLinearProblem) {
  MsckfOptions options;
  ImuState imu;
  imu.q_W_B = so3::expQuat(Vec3(0.2, 0.1, -0.3));
  MsckfState state(imu, options);
  state.augmentClone(0, Vec3::Zero());
  std::mt19937_64 rng(4);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd A(state.dim(), state.dim());
  for (int i = 0; i < A.size(); ++i) A(i) = normal(rng);
  state.P = 1e-3 * A * A.transpose() + 1e-4 * Eigen::MatrixXd::Identity(state.dim(), state.dim());
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(3, state.dim());
  H.block<3, 3>(0, ImuErrorIndex::kPosition).setIdentity();
  const Eigen::VectorXd r = Eigen::Vector3d(0.01, -0.02, 0.005);
  const double s2 = 1e-4;
  const Eigen::MatrixXd P_post = (state.P.inverse() + H.transpose() * H / s2).inverse();
  const Eigen::VectorXd dx = P_post * H.transpose() * r / s2;
  const Vec3 p_before = state.imu.p_W_B;
  ASSERT_TRUE(ekfUpdate(state, H, r, s2));
  SSF_EXPECT_MATRIX_NEAR(state.P, P_post, 1e-10);
  SSF_EXPECT_MATRIX_NEAR(state.imu.p_W_B - p_before, dx.segment<3>(ImuErrorIndex::kPosition), 1e-12);
}

}  // namespace
}  // namespace ssf
