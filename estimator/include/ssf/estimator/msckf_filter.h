#pragma once
// The MSCKF filter: IMU propagation, stochastic cloning, feature bookkeeping and the
// visual update (msckf_update.h), divergence detection and recovery (msckf_health.h).
//
// Per frame (camera time t, IMU time t + td):
//  1. propagate the IMU state and covariance to t + td through the buffered samples
//     (imu_propagation.h; a gap between samples is integrated with interpolated
//     readings and its process noise grows with the gap);
//  2. missing image: no clone and no update (a clone without observations carries
//     no information and would push informative clones out of the window);
//  3. clone the pose, add the observations to their tracks;
//  3a. zero_velocity.enabled and the frame still (zero_velocity_detector.h): a
//     zero-velocity update instead of 3-4 (no clone: a still clone adds no parallax);
//  4. update with tracks that ended (id absent in this frame) and, when the window
//     is over-full, with tracks seen by the oldest clone; then marginalize it.
// Features used in an update are removed, so no measurement is used twice.
//
// Divergence (checked after propagation and after the update, declared when the
// gate rejects most features for several frames in a row, and declared when the
// innovations over a window of frames are inconsistent with the covariance: slow
// drift, msckf_consistency_monitor.h) is recorded as a
// FailureEvent and followed by re-initialization from the last healthy state (a
// suspect frame, whose gate rejected most features, does not count as healthy):
// its pose extrapolated at constant velocity to the current time, biases kept, the
// window and tracks cleared, and the covariance set to (initial covariance + the
// healthy state's IMU/calibration covariance) times divergence.reinit_covariance_inflation.
//
// Not thread-safe.
#include <cstddef>
#include <deque>
#include <optional>
#include <unordered_map>
#include <vector>

#include "ssf/estimator/estimator.h"
#include "ssf/core/feature_frontend.h"
#include "ssf/estimator/msckf_consistency_monitor.h"
#include "ssf/estimator/msckf_options.h"
#include "ssf/estimator/msckf_relative_pose_update.h"
#include "ssf/estimator/msckf_state.h"
#include "ssf/estimator/msckf_update.h"
#include "ssf/estimator/relative_pose_measurement.h"

namespace ssf {

/// What happened at one frame.
struct MsckfFrameReport {
  bool processed = false;            ///< false: before initialization or IMU did not reach the frame
  bool cloned = false;
  int features_used = 0;             ///< passed triangulation and the gate
  int features_rejected_gate = 0;    ///< failed the chi-square test
  int features_failed_triangulation = 0;
  int measurement_rows = 0;          ///< after nullspace projection, before compression
  double nis_used = 0.0;             ///< sum of the used features' normalized innovation squared r^T S^-1 r [-]
  int nis_dof = 0;                   ///< their degrees of freedom (rows after nullspace projection) [-]
  bool diverged = false;             ///< a failure was detected (and the filter re-initialized)
  bool zero_velocity = false;        ///< declared still: zero-velocity update, no clone
};

class MsckfFilter {
 public:
  explicit MsckfFilter(MsckfOptions options = {});

  /// Starts the filter at `state` (IMU clock) with the initial covariance of the options.
  void initialize(const ImuState& state);
  /// The same with another initial covariance (e.g. options.known_state_initial_std).
  void initialize(const ImuState& state, const MsckfInitialStd& initial_std);
  bool initialized() const { return initialized_; }

  /// Non-finite samples and samples not after the previous one are dropped (counted).
  void feedImu(const ImuSample& sample);

  /// One camera frame at camera time t_cam_ns. `image_missing`: the frame carries no image.
  MsckfFrameReport feedFrame(TimestampNs t_cam_ns, const FrameObservations& observations, bool image_missing = false);

  /// Relative-pose update (msckf-learned) between the clones of the measurement's two
  /// frames; call after feedFrame() of its current frame. Never declares a divergence
  /// itself: a rejected measurement is only counted.
  RelativePoseUpdateResult feedRelativePose(const RelativePoseMeasurement& measurement);

  const MsckfState& state() const { return state_; }
  const MsckfOptions& options() const { return options_; }
  const std::vector<FailureEvent>& failures() const { return failures_; }
  std::size_t droppedImuSamples() const { return dropped_imu_samples_; }
  std::size_t zeroVelocityFrames() const { return zero_velocity_frames_; }
  std::size_t activeTracks() const { return tracks_.size(); }
  /// True when the buffered IMU reaches the frame's IMU time t_cam + td (the frame can be processed).
  bool imuCovers(TimestampNs t_cam_ns) const {
    return !imu_.empty() && imu_.back().t_ns >= t_cam_ns + secondsToNs(state_.td_s);
  }

 private:
  bool propagateTo(TimestampNs t_imu_ns, Eigen::Vector3d* omega_B);
  void update(const std::vector<std::uint64_t>& track_ids, MsckfFrameReport* report);
  void recover(TimestampNs t_cam_ns, TimestampNs t_imu_ns, const std::string& reason);
  void trimImuBuffer();
  std::vector<ImuSample> samplesUntil(TimestampNs t_imu_ns) const;
  bool zeroVelocityUpdateIfStill(const std::vector<ImuSample>& samples, double interval_s, const FrameObservations& observations);

  MsckfOptions options_;
  MsckfState state_;
  bool initialized_ = false;
  ImuState imu_first_estimate_;                         ///< IMU state after propagation, before the update (FEJ)
  std::optional<MsckfState> last_good_;                 ///< after the last healthy frame
  std::deque<ImuSample> imu_;                           ///< samples from just before the state time on
  std::unordered_map<std::uint64_t, FeatureTrack> tracks_;
  ChiSquareGate gate_;
  MsckfConsistencyMonitor consistency_;                 ///< slow-drift detection over a window of updates
  std::vector<FailureEvent> failures_;
  std::size_t dropped_imu_samples_ = 0;
  ZeroVelocityDetector zero_velocity_;                  ///< stillness votes (IMU, image)
  std::size_t zero_velocity_frames_ = 0;
  int suspect_frames_ = 0;                              ///< consecutive frames whose gate rejected most features
};

}  // namespace ssf
