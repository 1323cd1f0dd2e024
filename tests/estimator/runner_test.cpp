// Runner contract (time order, IMU bracketing, missing frames, ground-truth
// initialization) and the IMU dead-reckoning estimator driven through it.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ssf/estimator/dead_reckoning.h"
#include "ssf/estimator/runner.h"
#include "ssf/core/so3.h"

namespace ssf {
namespace {

constexpr TimestampNs kImuStep = 5'000'000;     // 200 Hz
constexpr TimestampNs kFrameStep = 50'000'000;  // 20 Hz

// Records the order of calls so the runner's contract can be checked.
class RecordingEstimator final : public Estimator {
 public:
  std::string name() const override { return "recording"; }
  void feedImu(const ImuSample& s) override { events.push_back("imu " + std::to_string(s.t_ns)); last_imu = s.t_ns; }
  void feedFrame(const FrameInput& f) override {
    events.push_back("frame " + std::to_string(f.t_ns) + (f.image.empty() ? " missing" : ""));
    imu_at_frame.push_back(last_imu);
  }
  void initializeFromState(const ImuState& s) override { events.push_back("init " + std::to_string(s.t_ns)); }
  std::optional<ImuState> currentState() const override { return std::nullopt; }
  const Trajectory& trajectory() const override { return trajectory_; }
  EstimatorDiagnostics diagnostics() const override { return {}; }

  std::vector<std::string> events;
  std::vector<TimestampNs> imu_at_frame;
  TimestampNs last_imu = -1;

 private:
  Trajectory trajectory_;
};

ImuSample stillSample(TimestampNs t_ns) { return ImuSample{t_ns, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}; }

Image dummyImage() {
  static const std::vector<std::uint8_t> pixels(16, 128);
  Image image;
  image.width = image.height = 4;
  image.stride = 4;
  image.data = pixels.data();
  return image;
}

TEST(Runner, FeedsImuUpToAndJustPastEachFrame) {
  RunnerInput input;
  for (int k = 0; k < 30; ++k) input.imu.push_back(stillSample(k * kImuStep));
  input.frames = {{12'000'000, 0, true}, {15'000'000, 1, false}, {50'000'000, 2, true}};
  input.load_image = [](const FrameSlot&) { return dummyImage(); };
  RecordingEstimator estimator;
  const RunResult result = runEstimator(estimator, input);
  EXPECT_TRUE(result.states.empty());   // never initialized: no state to record
  // Frame at 12 ms: samples 0, 5, 10 and the first after it, 15 ms.
  ASSERT_EQ(estimator.imu_at_frame.size(), 3u);
  EXPECT_EQ(estimator.imu_at_frame[0], 15'000'000);
  // Frame at 15 ms coincides with a sample: that sample and 20 ms.
  EXPECT_EQ(estimator.imu_at_frame[1], 20'000'000);
  EXPECT_EQ(estimator.imu_at_frame[2], 55'000'000);
  // imu 0, 5, 10, 15, frame 12, imu 20, frame 15 (missing).
  ASSERT_GE(estimator.events.size(), 7u);
  EXPECT_EQ(estimator.events[4], "frame 12000000");
  EXPECT_EQ(estimator.events[6], "frame 15000000 missing");
}

TEST(Runner, RejectsUnorderedInputAndMissingGroundTruth) {
  RecordingEstimator estimator;
  RunnerInput input;
  input.imu = {stillSample(10), stillSample(10)};
  EXPECT_THROW(runEstimator(estimator, input), std::invalid_argument);
  input.imu = {stillSample(10)};
  input.frames = {{20, 0, true}};
  RunnerOptions options;
  options.initialize_from_ground_truth = true;
  EXPECT_THROW(runEstimator(estimator, input, options), std::invalid_argument);
}

// Closed-form circular motion (see imu_propagation_test): truth and IMU readings.
struct Circle {
  double r = 4.0, w = 0.5;
  ImuState at(TimestampNs t_ns) const {
    const double t = nsToSeconds(t_ns);
    ImuState s;
    s.t_ns = t_ns;
    s.p_W_B = Eigen::Vector3d(r * std::cos(w * t), r * std::sin(w * t), 1.0);
    s.v_W = Eigen::Vector3d(-r * w * std::sin(w * t), r * w * std::cos(w * t), 0.0);
    s.q_W_B = so3::expQuat(Eigen::Vector3d(0.0, 0.0, w * t + M_PI / 2));
    return s;
  }
  ImuSample imu(TimestampNs t_ns) const {
    const double t = nsToSeconds(t_ns);
    const Eigen::Vector3d acc_W(-r * w * w * std::cos(w * t), -r * w * w * std::sin(w * t), 0.0);
    return ImuSample{t_ns, Eigen::Vector3d(0.0, 0.0, w), at(t_ns).q_W_B.conjugate() * (acc_W - kGravityW)};
  }
};

TEST(DeadReckoning, FollowsNoiseFreeMotionFromGroundTruthThroughMissingFrames) {
  const Circle circle;
  RunnerInput input;
  for (TimestampNs t = 0; t <= 10 * kNsPerSecond + kImuStep; t += kImuStep) input.imu.push_back(circle.imu(t));
  for (std::size_t i = 0; i * kFrameStep <= 10 * kNsPerSecond; ++i) {
    // Frames a little off the IMU grid; every 7th frame missing.
    input.frames.push_back({static_cast<TimestampNs>(i) * kFrameStep + 1'000'000, i, i % 7 != 3});
  }
  input.load_image = [](const FrameSlot&) { return dummyImage(); };
  input.ground_truth_state = [&](TimestampNs t) { return std::optional<ImuState>(circle.at(t)); };
  RunnerOptions options;
  options.initialize_from_ground_truth = true;
  std::size_t progress_calls = 0;
  options.progress = [&](std::size_t, std::size_t) { ++progress_calls; };

  ImuDeadReckoning estimator;
  const RunResult result = runEstimator(estimator, input, options);
  ASSERT_EQ(result.trajectory.size(), input.frames.size());
  EXPECT_EQ(progress_calls, input.frames.size());
  EXPECT_TRUE(result.diagnostics.initialized_from_ground_truth);
  EXPECT_EQ(result.diagnostics.frames_missing, 29u);  // i % 7 == 3 for i in [0, 200]
  EXPECT_TRUE(result.diagnostics.failures.empty());
  for (const StampedPose& pose : result.trajectory) {
    const ImuState truth = circle.at(pose.t_ns);
    ASSERT_LT((pose.T_W_B.translation() - truth.p_W_B).norm(), 1e-3) << "at " << pose.t_ns;
    ASSERT_LT(so3::angle(truth.q_W_B.conjugate() * pose.T_W_B.rotation()), 1e-8);
  }
  // One state per frame (the estimate after that frame), velocity included.
  ASSERT_EQ(result.states.size(), input.frames.size());
  for (std::size_t i = 0; i < result.states.size(); ++i) {
    const ImuState& state = result.states[i];
    EXPECT_GE(state.t_ns, input.frames[i].t_ns);
    ASSERT_LT((state.v_W - circle.at(state.t_ns).v_W).norm(), 1e-3) << "at " << state.t_ns;
  }
}

TEST(StaticInitializer, RecoversTiltAndGyroBiasOfAStillPlatform) {
  const Eigen::Quaterniond q_true = so3::expQuat(Eigen::Vector3d(0.1, -0.2, 0.7));
  const Eigen::Vector3d bias(0.01, -0.02, 0.03);
  std::vector<ImuSample> samples;
  for (int k = 0; k <= 400; ++k) {
    // Deterministic "noise": small alternating offsets.
    const double jitter = (k % 2 == 0 ? 1.0 : -1.0) * 1e-3;
    samples.push_back(ImuSample{k * kImuStep, bias + Eigen::Vector3d::Constant(jitter),
                                q_true.conjugate() * (-kGravityW) + Eigen::Vector3d::Constant(jitter)});
  }
  const StaticInitResult init = initializeStatic(samples);
  ASSERT_TRUE(init.state) << init.reason;
  // Gravity direction in the body frame must match; yaw is free.
  const Eigen::Vector3d z_true = q_true.conjugate() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d z_est = init.state->q_W_B.conjugate() * Eigen::Vector3d::UnitZ();
  EXPECT_LT(std::acos(std::min(1.0, z_true.dot(z_est))), 1e-4);
  EXPECT_LT((init.state->gyro_bias - bias).norm(), 1e-4);
  EXPECT_NEAR(init.state->t_ns, 400 * kImuStep, 0);
}

TEST(StaticInitializer, RefusesAMovingPlatformAndAShortWindow) {
  // Shaking along x: p = A sin(W t), so the accelerometer x axis swings by A W^2.
  const double amplitude = 0.5, rate = 4.0;  // 8 m/s^2 peak, std 5.7
  std::vector<ImuSample> samples;
  for (int k = 0; k <= 400; ++k) {
    const double t = nsToSeconds(k * kImuStep);
    samples.push_back(ImuSample{k * kImuStep, Eigen::Vector3d::Zero(),
                                Eigen::Vector3d(-amplitude * rate * rate * std::sin(rate * t), 0.0, 9.81)});
  }
  const StaticInitResult moving = initializeStatic(samples);
  EXPECT_FALSE(moving.state);
  EXPECT_NE(moving.reason.find("moving: accelerometer"), std::string::npos) << moving.reason;
  samples.resize(50);
  const StaticInitResult short_window = initializeStatic(samples);
  EXPECT_FALSE(short_window.state);
  EXPECT_NE(short_window.reason.find("window"), std::string::npos) << short_window.reason;
}

}  // namespace
}  // namespace ssf
