// groundTruthStateAt against states computed independently from a known motion:
// constant velocity and constant yaw rate, sampled at 100 Hz without velocities.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "ssf/pipeline/ground_truth_state.h"

namespace ssf {
namespace {

const Eigen::Vector3d kVelocity(1.5, -0.5, 0.25);  // [m/s]
constexpr double kYawRate = 0.4;                     // [rad/s]
constexpr TimestampNs kStep = 10'000'000;            // 100 Hz

Eigen::Vector3d positionAt(double t) { return Eigen::Vector3d(2.0, 1.0, 0.5) + kVelocity * t; }
Eigen::Quaterniond attitudeAt(double t) { return Eigen::Quaterniond(Eigen::AngleAxisd(kYawRate * t, Eigen::Vector3d::UnitZ())); }

std::vector<GroundTruthState> samples(bool with_velocity, bool with_biases) {
  std::vector<GroundTruthState> gt;
  for (int k = 0; k <= 100; ++k) {
    GroundTruthState s;
    s.t_ns = k * kStep;
    const double t = nsToSeconds(s.t_ns);
    s.T_W_B = SE3(attitudeAt(t), positionAt(t));
    if (with_velocity) s.v_W = kVelocity;
    if (with_biases) {
      s.gyro_bias = Eigen::Vector3d(0.01, 0.0, 0.0) * t;  // linear in time: interpolation is exact
      s.accel_bias = Eigen::Vector3d(0.0, -0.02, 0.0) * t;
    }
    gt.push_back(s);
  }
  return gt;
}

TEST(GroundTruthStateAt, InterpolatesBetweenSamples) {
  const std::vector<GroundTruthState> gt = samples(false, true);
  const TimestampNs t_ns = 37 * kStep + 3'000'000;  // 30 % of the way to the next sample
  const std::optional<ImuState> state = groundTruthStateAt(gt, t_ns);
  ASSERT_TRUE(state);
  const double t = nsToSeconds(t_ns);
  EXPECT_EQ(state->t_ns, t_ns);
  EXPECT_LT((state->p_W_B - positionAt(t)).norm(), 1e-12);
  EXPECT_LT(state->q_W_B.angularDistance(attitudeAt(t)), 1e-12);
  // Without velocities: the finite difference of the bracketing positions.
  EXPECT_LT((state->v_W - kVelocity).norm(), 1e-9);
  EXPECT_LT((state->gyro_bias - Eigen::Vector3d(0.01 * t, 0.0, 0.0)).norm(), 1e-12);
  EXPECT_LT((state->accel_bias - Eigen::Vector3d(0.0, -0.02 * t, 0.0)).norm(), 1e-12);
}

TEST(GroundTruthStateAt, ExactHitUsesTheNeighboursForVelocity) {
  const std::vector<GroundTruthState> gt = samples(false, false);
  for (const int k : {0, 50, 100}) {  // first, middle and last sample
    const std::optional<ImuState> state = groundTruthStateAt(gt, k * kStep);
    ASSERT_TRUE(state) << k;
    EXPECT_LT((state->p_W_B - gt[k].T_W_B.translation()).norm(), 1e-12) << k;
    EXPECT_LT((state->v_W - kVelocity).norm(), 1e-9) << k;
    EXPECT_TRUE(state->gyro_bias.isZero()) << k;  // absent biases are zero
  }
}

TEST(GroundTruthStateAt, UsesRecordedVelocities) {
  std::vector<GroundTruthState> gt = samples(true, false);
  for (GroundTruthState& s : gt) s.v_W = Eigen::Vector3d(0.0, 0.0, nsToSeconds(s.t_ns));  // not the motion's
  const std::optional<ImuState> state = groundTruthStateAt(gt, 20 * kStep + 5'000'000);
  ASSERT_TRUE(state);
  EXPECT_NEAR(state->v_W.z(), 0.205, 1e-12);
}

TEST(GroundTruthStateAt, NothingOutsideTheSpan) {
  const std::vector<GroundTruthState> gt = samples(false, false);
  EXPECT_FALSE(groundTruthStateAt(gt, -1));
  EXPECT_FALSE(groundTruthStateAt(gt, 100 * kStep + 1));
  EXPECT_FALSE(groundTruthStateAt({}, 0));
}

}  // namespace
}  // namespace ssf
