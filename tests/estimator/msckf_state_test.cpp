// MSCKF state: the first-estimate IMU transition against the RK4 variational
// transition, covariance propagation of cross terms, cloning and marginalization.
#include <gtest/gtest.h>

#include "numeric_diff.h"
#include "ssf/estimator/imu_propagation.h"
#include "ssf/estimator/msckf_state.h"
#include "ssf/core/so3.h"

namespace ssf {
namespace {

std::vector<ImuSample> wobblySamples() {
  std::vector<ImuSample> samples;
  for (int k = 0; k <= 10; ++k) {
    const double t = k * 0.005;
    samples.push_back({secondsToNs(t), Eigen::Vector3d(0.4 * std::sin(7 * t), -0.3, 0.9), Eigen::Vector3d(1.0 + t, -0.4, 9.9)});
  }
  return samples;
}

// With the first estimate equal to the start state, the closed-form attitude columns
// must reproduce the RK4 transition accumulated over the interval (to integration accuracy).
TEST(MsckfState, FirstEstimateTransitionMatchesVariationalTransition) {
  const auto samples = wobblySamples();
  ImuState start;
  start.q_W_B = so3::expQuat(Eigen::Vector3d(0.2, -0.1, 0.7));
  start.p_W_B = Eigen::Vector3d(1, 2, 3);
  start.v_W = Eigen::Vector3d(0.5, -1.0, 0.3);
  start.gyro_bias = Eigen::Vector3d(0.01, 0.0, -0.02);
  ImuState x = start;
  ImuTransition Phi = ImuTransition::Identity();
  ImuStepJacobians step;
  for (std::size_t k = 0; k + 1 < samples.size(); ++k) {
    x = propagateStep(x, samples[k], samples[k + 1], ImuNoise{}, &step);
    Phi = step.Phi * Phi;
  }
  ImuTransition closed = Phi;
  applyFirstEstimateTransition(start, x, &closed);
  SSF_EXPECT_MATRIX_NEAR(closed, Phi, 1e-9);
  // A different first estimate changes only the attitude columns.
  ImuState other = start;
  other.q_W_B = start.q_W_B * so3::expQuat(Eigen::Vector3d(0.05, 0.0, 0.0));
  other.v_W += Eigen::Vector3d(0.1, 0.0, 0.0);
  ImuTransition moved = Phi;
  applyFirstEstimateTransition(other, x, &moved);
  EXPECT_GT((moved.leftCols<3>() - Phi.leftCols<3>()).norm(), 1e-3);
  SSF_EXPECT_MATRIX_NEAR(moved.rightCols<12>(), Phi.rightCols<12>(), 0.0);
}

TEST(MsckfState, CloningAndMarginalizationKeepCovarianceStructure) {
  MsckfOptions options;
  ImuState imu;
  imu.v_W = Eigen::Vector3d(1.0, 0.0, 0.0);
  MsckfState state(imu, options);
  state.augmentClone(10, Eigen::Vector3d::Zero());
  ASSERT_EQ(state.dim(), 21);
  // The clone is a copy of the IMU pose: identical covariance blocks.
  SSF_EXPECT_MATRIX_NEAR(state.P.block(15, 15, 6, 6), state.P.topLeftCorner(6, 6), 0.0);
  SSF_EXPECT_MATRIX_NEAR(state.P.block(15, 0, 6, 15), state.P.topRows(6).leftCols(15), 0.0);
  // Propagate: the IMU-clone correlation follows Phi.
  ImuTransition Phi = ImuTransition::Identity();
  Phi.block<3, 3>(3, 6) = 0.1 * Eigen::Matrix3d::Identity();
  const Eigen::MatrixXd before = state.P;
  state.propagateCovariance(Phi, ImuCovariance::Identity() * 1e-6);
  SSF_EXPECT_MATRIX_NEAR(state.P.block(0, 15, 15, 6), Phi * before.block(0, 15, 15, 6), 1e-15);
  SSF_EXPECT_MATRIX_NEAR(state.P.block(15, 15, 6, 6), before.block(15, 15, 6, 6), 0.0);
  state.imu.p_W_B.x() += 0.1;
  state.augmentClone(20, Eigen::Vector3d::Zero());
  const Eigen::MatrixXd with_two = state.P;
  state.marginalizeClone(0);
  ASSERT_EQ(state.clones.size(), 1u);
  EXPECT_EQ(state.clones[0].t_cam_ns, 20);
  SSF_EXPECT_MATRIX_NEAR(state.P.topLeftCorner(15, 15), with_two.topLeftCorner(15, 15), 0.0);
  SSF_EXPECT_MATRIX_NEAR(state.P.block(15, 15, 6, 6), with_two.block(21, 21, 6, 6), 0.0);
  SSF_EXPECT_MATRIX_NEAR(state.P.block(0, 15, 15, 6), with_two.block(0, 21, 15, 6), 0.0);
}

}  // namespace
}  // namespace ssf
