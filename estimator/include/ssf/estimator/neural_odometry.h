#pragma once
// Neural-only odometry (the paper's method, Chen et al. CVPR 2019): integrates the
// learned relative poses, T_W_B(k) = T_W_B(k-1) * T_{B(k-1) B(k)}, with no filter or
// IMU propagation of its own. Holds only the torch-free RelativePoseSource interface,
// so estimator/ never sees torch (the learned/ library provides the network source).
//
// Initialization (the first frame fed):
//  - initializeFromState(state) given: the first frame gets state.pose() (benchmarking,
//    flagged in diagnostics), so the trajectory starts on ground truth;
//  - otherwise the first frame is at the origin with roll and pitch from gravity:
//    the mean accelerometer reading over the last `gravity_window_s` before the frame
//    is taken as the specific force of a body at rest, R_W_B a = |a| e_z, and the
//    rotation is the smallest one doing that (yaw is arbitrary, as for any odometry:
//    evaluate with SE3 or position+yaw alignment). Without IMU samples: identity.
// Every later frame gets a pose: a measurement composes onto the last pose; a frame
// without one (the source was reset) repeats the last pose and counts a failure.
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ssf/estimator/estimator.h"
#include "ssf/estimator/relative_pose_measurement.h"

namespace ssf {

struct NeuralOdometryOptions {
  std::string name = "neural-odometry";  ///< reported by name() (e.g. "neural-soft")
  double gravity_window_s = 0.5;         ///< [s] accelerometer averaging for the first pose's roll and pitch
  TimestampNs time_offset_ns = 0;        ///< td: t_imu = t_cam + td [ns] (state times are on the IMU clock)
};

class NeuralOdometry final : public Estimator {
 public:
  NeuralOdometry(std::shared_ptr<RelativePoseSource> source, NeuralOdometryOptions options = {});

  std::string name() const override { return options_.name; }
  void feedImu(const ImuSample& sample) override;
  void feedFrame(const FrameInput& frame) override;
  void initializeFromState(const ImuState& state) override;
  std::optional<ImuState> currentState() const override { return state_; }
  const Trajectory& trajectory() const override { return trajectory_; }
  EstimatorDiagnostics diagnostics() const override;

  /// Every measurement integrated, in order (for `ssf run --measurements`).
  const std::vector<RelativePoseMeasurement>& measurements() const { return measurements_; }

 private:
  SE3 initialPose() const;

  std::shared_ptr<RelativePoseSource> source_;
  NeuralOdometryOptions options_;
  std::deque<ImuSample> recent_imu_;     ///< for the gravity-levelled first pose
  std::optional<ImuState> given_state_;  ///< from initializeFromState
  std::optional<ImuState> state_;
  Trajectory trajectory_;
  std::vector<RelativePoseMeasurement> measurements_;
  EstimatorDiagnostics diagnostics_;
};

}  // namespace ssf
