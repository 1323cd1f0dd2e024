#pragma once
// IMU dead reckoning: integrates the IMU alone from its initial state. The
// honest baseline every visual-inertial estimator must beat on translation, and
// the simplest Estimator (it shows the interface end to end).
#include <optional>
#include <vector>

#include "ssf/estimator/estimator.h"
#include "ssf/estimator/imu_propagation.h"
#include "ssf/estimator/static_initializer.h"

namespace ssf {

struct DeadReckoningOptions {
  ImuNoise noise;                   ///< only used for the covariance diagnostics
  StaticInitOptions static_init;    ///< used unless initialized from a known state
  TimestampNs time_offset_ns = 0;   ///< td: t_imu = t_cam + td [ns]
};

class ImuDeadReckoning final : public Estimator {
 public:
  explicit ImuDeadReckoning(DeadReckoningOptions options = {});

  std::string name() const override { return "imu-dead-reckoning"; }
  void feedImu(const ImuSample& sample) override;
  void feedFrame(const FrameInput& frame) override;
  void initializeFromState(const ImuState& state) override;
  std::optional<ImuState> currentState() const override { return state_; }
  const Trajectory& trajectory() const override { return trajectory_; }
  EstimatorDiagnostics diagnostics() const override { return diagnostics_; }

 private:
  DeadReckoningOptions options_;
  std::vector<ImuSample> buffer_;   ///< samples from the state's time on
  std::optional<ImuState> state_;
  Trajectory trajectory_;
  EstimatorDiagnostics diagnostics_;
};

}  // namespace ssf
