// The window's health after a solve (FailureDetectionOptions) and the recovery from a
// failure: report it and restart from the last good state.
#include <algorithm>

#include "sliding_window_state.h"
#include "ssf/estimator/optimizer/sliding_window_estimator.h"

namespace ssf::optimizer {

std::optional<std::string> SlidingWindowEstimator::checkState() const {
  const FailureDetectionOptions& f = options_.failure;
  for (std::size_t k = 1; k < window_.size(); ++k) {
    // A velocity jump no platform makes: an IMU outlier the optimizer followed.
    const double dt = nsToSeconds(window_[k]->t_imu_ns - window_[k - 1]->t_imu_ns);
    const double acceleration = (window_[k]->v() - window_[k - 1]->v()).norm() / dt;
    if (acceleration > f.max_acceleration_mps2) {
      return "velocity jump of " + std::to_string(acceleration) + " m/s^2 exceeds the limit";
    }
  }
  for (const auto& frame : window_) {
    if (!finiteState(*frame)) return std::string("non-finite state");
    if (frame->v().norm() > f.max_speed_mps) return "speed " + std::to_string(frame->v().norm()) + " m/s exceeds the limit";
    if (frame->bg().norm() > f.max_gyro_bias_radps) return std::string("gyroscope bias exceeds the limit");
    if (frame->ba().norm() > f.max_accel_bias_mps2) return std::string("accelerometer bias exceeds the limit");
  }
  return std::nullopt;
}

std::optional<std::string> SlidingWindowEstimator::checkSolve(const SolveResult& result, std::size_t observed_features) {
  const FailureDetectionOptions& f = options_.failure;
  const WindowFrame& newest = *window_.back();
  if (window_.size() > 1) {
    const double jump = (Eigen::Vector3d(newest.pose[0], newest.pose[1], newest.pose[2]) - newest.p_predicted).norm();
    if (jump > f.max_position_jump_m) {
      return "position " + std::to_string(jump) + " m away from its IMU prediction exceeds the limit";
    }
  }
  if (result.residual_dims > 0) {
    const double mean_chi2 = 2.0 * result.final_cost / static_cast<double>(result.residual_dims);
    if (mean_chi2 > f.max_mean_chi2) return "mean chi-square " + std::to_string(mean_chi2) + " exceeds the limit";
  }
  if (usesVisual()) return visualStarvation(result, observed_features);
  return std::nullopt;
}

std::optional<std::string> SlidingWindowEstimator::visualStarvation(const SolveResult& result,
                                                                    std::size_t observed_features) {
  const FailureDetectionOptions& f = options_.failure;
  // A still or barely moving camera gives its tracks no parallax: they cannot triangulate,
  // which says nothing against the state. Starved means few tracks in the solve while
  // tracks that had parallax failed to triangulate or to project.
  const bool starved = !window_.back()->still && static_cast<int>(observed_features) >= f.starvation_min_observed &&
                       static_cast<int>(result.features) < f.starvation_min_tracks &&
                       static_cast<int>(result.unexplained) >= f.starvation_min_tracks;
  if (!starved) {
    starved_frames_ = 0;
  } else if (starved_frames_++ == 0) {
    good_before_starvation_ = last_good_;
  }
  if (starved_frames_ < f.max_starved_frames) return std::nullopt;
  starved_frames_ = 0;
  // Restart from the state before the run began: the run's states already followed the divergence.
  if (good_before_starvation_) last_good_ = good_before_starvation_;
  return std::to_string(f.max_starved_frames) + " frames whose features the state does not explain (visual-inertial divergence)";
}

void SlidingWindowEstimator::recoverFromFailure(const PendingFrame& frame, const std::string& reason,
                                                const std::optional<Eigen::Vector3d>& velocity_W) {
  diagnostics_.failures.push_back({frame.t_cam_ns, reason});
  const TimestampNs t_imu_ns = frame.t_cam_ns + options_.time_offset_ns;
  ImuState state = last_good_ ? *last_good_ : ImuState{};
  if (velocity_W && velocity_W->allFinite()) state.v_W = *velocity_W;
  // Constant-velocity extrapolation: the IMU may be what failed.
  const double dt = std::max(0.0, nsToSeconds(t_imu_ns - state.t_ns));
  if (!state.v_W.allFinite() || state.v_W.norm() > options_.failure.max_speed_mps) state.v_W.setZero();
  state.p_W_B += state.v_W * dt;
  state.t_ns = t_imu_ns;
  PendingFrame restart = frame;
  restart.learned.reset();
  startWindow(state, restart, options_.failure.reinit_std_inflation, false);
  recordPose(frame);
}

}  // namespace ssf::optimizer
