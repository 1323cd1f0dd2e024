#pragma once
// The sliding window's state (private to ssf::optimizer): a window frame with its blocks
// and the factors to its predecessor, a visual track, and the gauge prior that fixes the
// first frame. The frame's blocks are what Ceres optimizes: their addresses must not move.
#include <array>
#include <chrono>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include <ceres/loss_function.h>

#include "ssf/estimator/imu_state.h"
#include "ssf/estimator/optimizer/imu_factor.h"
#include "ssf/estimator/optimizer/imu_preintegration.h"
#include "ssf/estimator/optimizer/marginalization.h"
#include "ssf/estimator/optimizer/pose_manifold.h"
#include "ssf/estimator/optimizer/sliding_window_options.h"
#include "ssf/estimator/relative_pose_measurement.h"
#include "ssf/core/se3.h"

namespace ssf::optimizer {

struct WindowFrame {
  std::uint64_t id = 0;
  TimestampNs t_cam_ns = 0;
  TimestampNs t_imu_ns = 0;
  std::size_t index = 0;
  bool image_missing = false;
  std::array<double, kPoseSize> pose{};            ///< [p, q(x, y, z, w)]
  std::array<double, kSpeedBiasSize> speed_bias{};  ///< [v, bg, ba]
  // Factors from the previous window frame to this one (absent for the first).
  std::shared_ptr<ImuPreintegration> preintegration;
  std::unique_ptr<ImuFactor> imu_factor;
  std::unique_ptr<ceres::LossFunction> imu_loss;    ///< the information scale of a bridged IMU hole; else null
  bool imu_gap = false;
  bool imu_gated = false;   ///< the IMU factor failed its chi-square test (imu_loss scales it down)
  bool still = false;       ///< at rest since the previous frame (zero-velocity factors)
  Eigen::Vector3d still_mean_gyro = Eigen::Vector3d::Zero();   ///< mean gyro reading over that rest
  std::size_t still_samples = 0;                               ///< IMU samples in it
  std::optional<RelativePoseMeasurement> learned;   ///< T_{B(prev) B(this)}
  std::optional<Eigen::Vector3d> learned_rotation_floor;   ///< [rad²] from the gyro check; nullopt: none yet
  Eigen::Vector3d p_predicted = Eigen::Vector3d::Zero();   ///< IMU prediction of the position, before the solve
  // The learned translation-bias state (LearnedResidualOptions::translation_bias_*), when enabled.
  std::array<double, 3> learned_bias{};            ///< b [m] in B(prev): the slow part of the network's error
  std::optional<Eigen::Vector3d> bias_std;         ///< stationary std of b [m] (from this pair's network σ)
  bool bias_prior = false;                         ///< the window's first b: N(0, bias_std²) (a start or a fallback)
  Eigen::Vector3d bias_alpha = Eigen::Vector3d::Zero();   ///< α per axis: the slow share of this pair's variance

  SE3 T_W_B() const {
    return SE3(Eigen::Quaterniond(pose[6], pose[3], pose[4], pose[5]), Eigen::Vector3d(pose[0], pose[1], pose[2]));
  }
  void setPose(const SE3& T) {
    Eigen::Map<Eigen::Vector3d>(pose.data()) = T.translation();
    Eigen::Map<Eigen::Vector4d>(pose.data() + 3) = T.rotation().coeffs();
  }
  Eigen::Map<Eigen::Vector3d> v() { return Eigen::Map<Eigen::Vector3d>(speed_bias.data()); }
  Eigen::Map<Eigen::Vector3d> bg() { return Eigen::Map<Eigen::Vector3d>(speed_bias.data() + 3); }
  Eigen::Map<Eigen::Vector3d> ba() { return Eigen::Map<Eigen::Vector3d>(speed_bias.data() + 6); }
  Eigen::Vector3d v() const { return Eigen::Vector3d(speed_bias[0], speed_bias[1], speed_bias[2]); }
  Eigen::Vector3d bg() const { return Eigen::Vector3d(speed_bias[3], speed_bias[4], speed_bias[5]); }
  Eigen::Vector3d ba() const { return Eigen::Vector3d(speed_bias[6], speed_bias[7], speed_bias[8]); }
};

/// Oldest first; unique_ptr keeps the block addresses stable.
using WindowFrames = std::deque<std::unique_ptr<WindowFrame>>;

struct WindowTrack {
  std::vector<std::pair<std::uint64_t, Eigen::Vector2d>> observations;  ///< (frame id, xy), increasing ids
  bool has_depth = false;
  double inverse_depth = 0.0;   ///< [1/m] along the anchor (first) observation's bearing
  bool in_problem = false;      ///< used by the last solve
};

/// The window frame with this id (ids are consecutive from the front).
inline WindowFrame& windowFrame(const WindowFrames& window, std::uint64_t id) {
  return *window[id - window.front()->id];
}

ImuState frameState(const WindowFrame& frame);

/// Both blocks of the frame are finite.
bool finiteState(const WindowFrame& frame);

/// 1 on the axes whose slow share α is in the learned factor (α > 0), else 0.
inline Eigen::Vector3d biasGain(const Eigen::Vector3d& alpha) {
  return (alpha.array() > 0.0).cast<double>().matrix();
}

/// The gauge prior r = diag(1/(inflation σ)) (x ⊟ x0) on the frame's pose and speed-bias
/// blocks at their current values, σ from InitialStdOptions (the still velocity σ after a
/// static start).
std::unique_ptr<MarginalizationPrior> makeGaugePrior(WindowFrame& frame, const InitialStdOptions& initial_std,
                                                     double std_inflation, bool static_start);

/// Wall time since `start` [ms], for the diagnostics' timings.
inline double elapsedMs(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace ssf::optimizer
