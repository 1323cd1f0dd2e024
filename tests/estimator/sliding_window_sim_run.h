#pragma once
// Runs the sliding-window estimator over a FeatureSimulation through the runner and
// measures its trajectory against the truth (shared by the sliding-window tests and
// bench/sliding_window_bench.cpp). Also a RelativePoseSource that replays the true
// relative body poses with seeded Gaussian noise of a known variance: a stand-in
// network whose error statistics are exactly what it claims.
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <random>

#include "feature_simulation.h"
#include "ssf/estimator/optimizer/sliding_window_estimator.h"
#include "ssf/estimator/runner.h"

namespace ssf::test {

/// True T_{B(k-1) B(k)} composed with Exp(n), n ~ N(0, diag(variance)) in the [rho; phi] order.
class GroundTruthReplaySource final : public RelativePoseSource {
 public:
  GroundTruthReplaySource(const FeatureSimulation& sim, const Vector6d& variance, std::uint64_t seed)
      : sim_(sim), variance_(variance), rng_(seed) {}

  std::string name() const override { return "ground-truth-replay"; }
  void feedImu(const ImuSample&) override { ++samples_since_frame_; }
  std::optional<RelativePoseMeasurement> feedFrame(const FrameInput& frame) override {
    const TimestampNs td_ns = sim_.options().time_offset_ns;
    const SE3 T_W_curr = sim_.trueState(frame.t_ns + td_ns).pose();
    std::optional<RelativePoseMeasurement> out;
    if (previous_) {
      RelativePoseMeasurement m;
      m.t_prev_ns = previous_->t_ns;
      m.t_curr_ns = frame.t_ns;
      m.index = frame.index;
      Vector6d noise;
      std::normal_distribution<double> normal(0.0, 1.0);
      for (int i = 0; i < 6; ++i) noise(i) = std::sqrt(variance_(i)) * normal(rng_);
      m.T_prev_curr = previous_->T_W_B.inverse() * T_W_curr * SE3::exp(noise);
      m.variance = variance_;
      m.has_predicted_variance = true;
      m.image_missing = frame.image.empty() || previous_missing_;
      m.imu_missing = samples_since_frame_ == 0;
      out = m;
    }
    previous_ = StampedPose{frame.t_ns, T_W_curr};
    previous_missing_ = frame.image.empty();
    samples_since_frame_ = 0;
    return out;
  }
  void reset() override { previous_.reset(); }

 private:
  const FeatureSimulation& sim_;
  Vector6d variance_;
  std::mt19937_64 rng_;
  std::optional<StampedPose> previous_;
  bool previous_missing_ = false;
  std::size_t samples_since_frame_ = 0;
};

inline optimizer::SlidingWindowOptions slidingWindowSimulationOptions(const FeatureSimulation& sim,
                                                                      optimizer::SlidingWindowMode mode) {
  optimizer::SlidingWindowOptions options;
  options.mode = mode;
  options.imu_noise = sim.options().imu_noise;
  options.T_B_C = sim.T_B_C();
  options.time_offset_ns = sim.options().time_offset_ns;
  options.visual.focal_length_px = sim.options().focal_px;
  options.visual.pixel_noise_px = sim.options().pixel_noise_px;
  // Iteration-bounded, not time-bounded: a wall-time budget makes results depend on the
  // machine's load, and tests and benchmarks must be reproducible.
  options.solver.max_solver_time_s = 10.0;
  return options;
}

/// The simulation as runner input: IMU, frame slots (missing ones without pixels) and truth.
inline RunnerInput simulationRunnerInput(const FeatureSimulation& sim) {
  RunnerInput input;
  input.imu = sim.imu();
  for (std::size_t i = 0; i < sim.frames().size(); ++i) {
    input.frames.push_back({sim.frames()[i].t_ns, i, !sim.frames()[i].missing});
  }
  static const std::uint8_t pixel = 0;
  input.load_image = [](const FrameSlot&) {
    Image image;
    image.width = image.height = 1;
    image.stride = 1;
    image.data = &pixel;
    return image;
  };
  const TimestampNs td_ns = sim.options().time_offset_ns;
  input.ground_truth_state = [&sim, td_ns](TimestampNs t_cam) {
    ImuState s = sim.trueState(t_cam + td_ns);
    return std::optional<ImuState>(s);
  };
  return input;
}

/// The simulated tracks of a frame, as the KLT front end would return them.
inline FeatureFrontend simulatedFrontend(const FeatureSimulation& sim) {
  return [&sim](const FrameInput& frame) { return sim.frames()[frame.index].observations; };
}

struct TrajectoryErrors {
  double position_rmse_m = 0.0;
  double final_position_error_m = 0.0;
  double max_position_error_m = 0.0;
  double rotation_rmse_rad = 0.0;
  std::size_t poses = 0;
  bool finite = true;
};

inline TrajectoryErrors trajectoryErrors(const FeatureSimulation& sim, const Trajectory& trajectory) {
  TrajectoryErrors e;
  const TimestampNs td_ns = sim.options().time_offset_ns;
  double sum_p = 0.0, sum_r = 0.0;
  for (const StampedPose& pose : trajectory) {
    if (!pose.T_W_B.translation().allFinite() || !pose.T_W_B.rotation().coeffs().allFinite()) {
      e.finite = false;
      continue;
    }
    const SE3 truth = sim.trueState(pose.t_ns + td_ns).pose();
    const double dp = (truth.translation() - pose.T_W_B.translation()).norm();
    const double dr = so3::angle(truth.rotation().conjugate() * pose.T_W_B.rotation());
    sum_p += dp * dp;
    sum_r += dr * dr;
    e.max_position_error_m = std::max(e.max_position_error_m, dp);
    e.final_position_error_m = dp;
    ++e.poses;
  }
  if (e.poses > 0) {
    e.position_rmse_m = std::sqrt(sum_p / static_cast<double>(e.poses));
    e.rotation_rmse_rad = std::sqrt(sum_r / static_cast<double>(e.poses));
  }
  return e;
}

/// Feature-level simulation options with only seed and duration changed.
inline FeatureSimOptions simOptions(std::uint64_t seed, double duration_s) {
  FeatureSimOptions options;
  options.duration_s = duration_s;
  options.seed = seed;
  return options;
}

/// Runs an estimator over a simulation, started from the true state.
inline RunResult runFromGroundTruth(const FeatureSimulation& sim, Estimator& estimator) {
  const RunnerInput input = simulationRunnerInput(sim);
  RunnerOptions runner_options;
  runner_options.initialize_from_ground_truth = true;
  return runEstimator(estimator, input, runner_options);
}

/// A learned measurement noise of 1 cm and 0.3 deg per frame pair (20 Hz).
inline Vector6d replayVariance() {
  Vector6d variance;
  variance << Eigen::Vector3d::Constant(1e-4), Eigen::Vector3d::Constant(std::pow(0.3 * M_PI / 180.0, 2));
  return variance;
}

/// The variance a confident network claims, 1 cm and 0.05 deg per frame pair: the bad
/// networks of the robustness tests claim it whatever their real errors are.
inline Vector6d confidentNetworkVariance() {
  Vector6d variance;
  variance << Eigen::Vector3d::Constant(1e-4), Eigen::Vector3d::Constant(std::pow(0.05 * M_PI / 180.0, 2));
  return variance;
}

}  // namespace ssf::test
