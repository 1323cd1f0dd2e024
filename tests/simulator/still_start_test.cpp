// The still start (still_start.h): the platform rests at the first pose, then eases
// into the profile's motion with derivatives that match central differences of the
// pose (so the synthesized IMU is consistent), and a still-start MAV sequence lets the
// static initializer find gravity during the rest.
#include <cmath>

#include <gtest/gtest.h>

#include "ssf/estimator/static_initializer.h"
#include "ssf/simulator/scenario.h"
#include "ssf/simulator/simulation.h"
#include "ssf/simulator/still_start.h"

namespace ssf::simulator {
namespace {

TEST(StillStart, RestsThenEasesInWithConsistentDerivatives) {
  SimulationConfig config = defaultSimulationConfig(MotionProfile::kMav);
  config.duration_s = 8.0;
  Scenario plain = generateMavScenario(config.mav, config.duration_s, 3);
  const KinematicState first = plain.trajectory->evaluate(0.0);
  const StillStartTrajectory still(std::move(plain.trajectory), 1.5, 1.0);
  for (double t : {0.0, 0.7, 1.5}) {
    const KinematicState s = still.evaluate(t);
    EXPECT_NEAR((s.T_W_B.translation() - first.T_W_B.translation()).norm(), 0.0, 1e-12) << t;
    EXPECT_NEAR(s.v_W.norm() + s.a_W.norm() + s.omega_B.norm(), 0.0, 1e-12) << t;
  }
  // Central differences of position and velocity, in the ramp and after it.
  const double h = 1e-5;
  for (double t : {1.8, 2.2, 2.45, 3.0, 6.0}) {
    const KinematicState s = still.evaluate(t), a = still.evaluate(t - h), b = still.evaluate(t + h);
    const Eigen::Vector3d v_num = (b.T_W_B.translation() - a.T_W_B.translation()) / (2 * h);
    const Eigen::Vector3d a_num = (b.v_W - a.v_W) / (2 * h);
    EXPECT_LT((v_num - s.v_W).norm(), 1e-5 * (1.0 + s.v_W.norm())) << t;
    EXPECT_LT((a_num - s.a_W).norm(), 1e-4 * (1.0 + s.a_W.norm())) << t;
    const Eigen::Vector3d w_num = so3::log(Eigen::Matrix3d(a.T_W_B.rotationMatrix().transpose() * b.T_W_B.rotationMatrix())) / (2 * h);
    EXPECT_LT((w_num - s.omega_B).norm(), 1e-4 * (1.0 + s.omega_B.norm())) << t;
  }
}

TEST(StillStart, SimulationConfigKeyGivesAStillImuWindow) {
  SimulationConfig config = defaultSimulationConfig(MotionProfile::kMav);
  config.duration_s = 6.0;
  config.still_start_s = 1.5;
  const Simulation sim(config);
  std::vector<ImuSample> rest;
  for (const ImuSample& s : sim.sequence().imu) {
    const double t = nsToSeconds(s.t_ns - config.start_time_ns);
    if (t <= 1.2) rest.push_back(s);
  }
  const StaticInitResult at_rest = initializeStatic(rest);
  ASSERT_TRUE(at_rest.state.has_value()) << at_rest.reason;
  // Gravity direction of the first pose (the MAV rests tilted along its first thrust).
  const Eigen::Vector3d z_true = sim.sequence().ground_truth.front().T_W_B.rotationMatrix().transpose() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d z_est = at_rest.state->q_W_B.toRotationMatrix().transpose() * Eigen::Vector3d::UnitZ();
  EXPECT_LT(std::acos(std::min(1.0, z_true.dot(z_est))), 0.01);
  EXPECT_LT((sim.sequence().ground_truth.front().v_W.value_or(Eigen::Vector3d::Ones())).norm(), 1e-9);
}

}  // namespace
}  // namespace ssf::simulator
