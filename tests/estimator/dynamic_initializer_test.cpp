// Dynamic initialization (dynamic_initializer.h) on the feature-level simulation
// (feature_simulation.h): from windows of a moving flight it must recover the body-frame
// velocity and the gravity direction (both yaw-free) against the true state; it must
// refuse windows without parallax and windows whose IMU disagrees with the images.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "feature_simulation.h"
#include "msckf_sim_run.h"
#include "ssf/estimator/dynamic_initializer.h"
#include "ssf/estimator/msckf_estimator.h"
#include "ssf/estimator/runner.h"

namespace ssf {
namespace {

/// The frames of [t0, t0 + window) on the IMU clock.
std::vector<DynamicInitFrame> window(const test::FeatureSimulation& sim, double t0_s, double window_s) {
  std::vector<DynamicInitFrame> frames;
  const TimestampNs td = sim.options().time_offset_ns;
  for (const test::SimFrame& f : sim.frames()) {
    const double t = nsToSeconds(f.t_ns + td);
    if (!f.missing && t >= t0_s && t <= t0_s + window_s + 1e-9) frames.push_back({f.t_ns + td, f.observations});
  }
  return frames;
}

struct StartError {
  double velocity_mps = 0.0;   ///< body-frame velocity error
  double gravity_rad = 0.0;    ///< angle between the true and estimated gravity in the body
};

StartError errorAgainstTruth(const test::FeatureSimulation& sim, const ImuState& state) {
  const ImuState truth = sim.trueState(state.t_ns);
  StartError e;
  e.velocity_mps = (state.q_W_B.conjugate() * state.v_W - truth.q_W_B.conjugate() * truth.v_W).norm();
  const Eigen::Vector3d up_est = state.q_W_B.conjugate() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d up_true = truth.q_W_B.conjugate() * Eigen::Vector3d::UnitZ();
  e.gravity_rad = std::acos(std::clamp(up_est.dot(up_true), -1.0, 1.0));
  return e;
}

test::FeatureSimOptions flight(bool noisy) {
  test::FeatureSimOptions o;
  o.duration_s = 16.0;
  o.seed = 7;
  if (!noisy) {
    o.add_imu_noise = false;
    o.pixel_noise_px = 0.0;
    o.gyro_bias.setZero();
    o.accel_bias.setZero();
  }
  return o;
}

TEST(DynamicInit, RecoversVelocityAndGravityExactlyWithoutNoise) {
  const test::FeatureSimulation sim(flight(false));
  const DynamicInitOptions options;
  for (const double t0 : {1.0, 6.0, 11.0}) {
    const DynamicInitResult r = initializeDynamic(sim.imu(), window(sim, t0, options.window_s), sim.T_B_C(),
                                                  sim.options().focal_px, options);
    ASSERT_TRUE(r.state) << t0 << ": " << r.reason;
    EXPECT_NEAR(r.gravity_norm, 9.81, 1e-3) << t0;
    const StartError e = errorAgainstTruth(sim, *r.state);
    // Only the midpoint integration of the 200 Hz IMU separates it from the truth.
    EXPECT_LT(e.velocity_mps, 1e-3) << t0;
    EXPECT_LT(e.gravity_rad, 1e-4) << t0;
    EXPECT_GE(r.features, 20) << t0;
  }
}

TEST(DynamicInit, NoisyWindowsStartWithinTheCovarianceItClaims) {
  const test::FeatureSimulation sim(flight(true));  // 0.5 px, EuRoC-like IMU noise and biases
  const DynamicInitOptions options;
  for (const double t0 : {1.0, 4.0, 7.0, 10.0, 13.0}) {
    const DynamicInitResult r = initializeDynamic(sim.imu(), window(sim, t0, options.window_s), sim.T_B_C(),
                                                  sim.options().focal_px, options);
    ASSERT_TRUE(r.state) << t0 << ": " << r.reason;
    const StartError e = errorAgainstTruth(sim, *r.state);
    // Within the initial std the filter is given (3 sigma would be 0.9 m/s, 0.09 rad).
    EXPECT_LT(e.velocity_mps, options.velocity_std_mps) << t0;
    EXPECT_LT(e.gravity_rad, options.attitude_std_rad) << t0;
  }
}

TEST(DynamicInit, RefusesAWindowWithoutParallax) {
  const test::FeatureSimulation sim(flight(false));
  std::vector<DynamicInitFrame> frames = window(sim, 2.0, 1.0);
  for (DynamicInitFrame& f : frames) f.observations = frames.front().observations;  // nothing moves in the image
  const DynamicInitResult r = initializeDynamic(sim.imu(), frames, sim.T_B_C(), sim.options().focal_px, {});
  EXPECT_FALSE(r.state);
  EXPECT_NE(r.reason.find("parallax"), std::string::npos) << r.reason;
}

TEST(DynamicInit, RefusesAWindowWhoseImuDisagrees) {
  const test::FeatureSimulation sim(flight(false));
  std::vector<ImuSample> doubled = sim.imu();  // a wrong accelerometer scale
  for (ImuSample& s : doubled) s.accel *= 2.0;
  const DynamicInitResult r = initializeDynamic(doubled, window(sim, 2.0, 1.0), sim.T_B_C(), sim.options().focal_px, {});
  EXPECT_FALSE(r.state);
  EXPECT_NE(r.reason.find("disagrees"), std::string::npos) << r.reason;
  EXPECT_GT(r.gravity_norm, 15.0);  // the vision takes the scale; gravity doubles with it
}

TEST(DynamicInit, WaitsForEnoughFramesAndImu) {
  const test::FeatureSimulation sim(flight(false));
  const std::vector<DynamicInitFrame> frames = window(sim, 2.0, 1.0);
  EXPECT_FALSE(initializeDynamic(sim.imu(), {frames.begin(), frames.begin() + 3}, sim.T_B_C(), 460.0, {}).state);
  const std::vector<ImuSample> short_imu(sim.imu().begin(), sim.imu().begin() + 300);  // ends at 1.5 s
  const DynamicInitResult r = initializeDynamic(short_imu, frames, sim.T_B_C(), 460.0, {});
  EXPECT_NE(r.reason.find("IMU does not cover"), std::string::npos) << r.reason;
}

/// The MSCKF estimator on the simulated tracks through the runner, starting itself.
RunResult runMsckfStartingItself(const test::FeatureSimulation& sim, InitializationMode mode) {
  MsckfEstimatorOptions options;
  options.filter = test::simulationFilterOptions(sim);
  options.initialization = mode;
  MsckfEstimator estimator(options, [&](const FrameInput& frame) { return sim.frames()[frame.index].observations; });
  RunnerInput input;
  input.imu = sim.imu();
  for (std::size_t i = 0; i < sim.frames().size(); ++i) input.frames.push_back({sim.frames()[i].t_ns, i, true});
  static const std::uint8_t pixel = 0;
  input.load_image = [](const FrameSlot&) {
    Image image;
    image.width = image.height = image.stride = 1;
    image.data = &pixel;
    return image;
  };
  return runEstimator(estimator, input, {});
}

/// Final position error after aligning the first pose's position and yaw with the truth
/// (what the start cannot know).
double finalErrorAlignedAtStart(const test::FeatureSimulation& sim, const Trajectory& trajectory) {
  const ImuState first = sim.trueState(trajectory.front().t_ns);
  const Eigen::Matrix3d dR = first.q_W_B.toRotationMatrix() * trajectory.front().T_W_B.rotation().toRotationMatrix().transpose();
  const Eigen::AngleAxisd yaw(std::atan2(dR(1, 0), dR(0, 0)), Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d p = first.p_W_B + yaw * (trajectory.back().T_W_B.translation() - trajectory.front().T_W_B.translation());
  return (p - sim.trueState(trajectory.back().t_ns).p_W_B).norm();
}

TEST(MsckfDynamicStart, StartsInFlightAndTracks) {
  const test::FeatureSimulation sim(flight(true));  // moving from the first sample
  const RunResult still = runMsckfStartingItself(sim, InitializationMode::kStatic);
  EXPECT_FALSE(still.diagnostics.initialized_at_ns) << "a static start must not accept a moving platform";
  EXPECT_TRUE(still.trajectory.empty());

  for (const InitializationMode mode : {InitializationMode::kDynamic, InitializationMode::kAuto}) {
    const RunResult run = runMsckfStartingItself(sim, mode);
    ASSERT_TRUE(run.diagnostics.initialized_at_ns) << toString(mode) << ": " << run.diagnostics.not_started_reason;
    EXPECT_EQ(run.diagnostics.start, "dynamic");
    EXPECT_LT(nsToSeconds(*run.diagnostics.initialized_at_ns - sim.imu().front().t_ns), 1.2);  // window 1 s + a frame
    EXPECT_TRUE(run.diagnostics.failures.empty());
    ASSERT_GE(run.trajectory.size(), sim.frames().size() - 25);
    // About 19 m in 15 s from a start that knew nothing: measured 0.075 m (0.4 %), limit 1 %.
    const double distance = test::FeatureSimulation::distance(nsToSeconds(run.trajectory.front().t_ns), 16.0);
    EXPECT_LT(finalErrorAlignedAtStart(sim, run.trajectory), 0.01 * distance) << toString(mode);
  }
}

}  // namespace
}  // namespace ssf
