#pragma once
// The one interface every estimator implements (DESIGN §1). The runner feeds IMU
// samples and frames in time order; the estimator answers with its state, the
// trajectory it has produced and diagnostics. Nothing here knows which estimator
// it is: MSCKF, sliding window and neural odometry all plug in the same way.
//
// Contract: feedFrame(t) is called only after every IMU sample with t_ns <= t and
// the first sample after t have been fed (so the interval up to the frame is
// bracketed). A frame may be missing (`image.empty()`): the estimator still
// records a pose for it (e.g. propagated by the IMU), so every frame time of the
// sequence has an estimate once the estimator is initialized.
// Estimators are not thread-safe: one runner drives one estimator.
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "ssf/core/feature_frontend.h"
#include "ssf/core/image.h"
#include "ssf/estimator/imu.h"
#include "ssf/estimator/imu_state.h"
#include "ssf/core/stamped_pose.h"

namespace ssf {

struct FailureEvent {
  TimestampNs t_ns = 0;     ///< when it was detected [ns]
  std::string reason;       ///< e.g. "covariance not positive definite"
};

struct EstimatorDiagnostics {
  std::size_t imu_samples = 0;
  std::size_t frames = 0;
  std::size_t frames_missing = 0;
  bool initialized_from_ground_truth = false;   ///< benchmarking mode, flagged in outputs
  std::optional<TimestampNs> initialized_at_ns; ///< first initialization
  std::string start = "static";                 ///< how it started itself: static | dynamic
  std::string not_started_reason;               ///< while not initialized: why the last try was refused
  std::vector<FailureEvent> failures;           ///< divergences detected (then re-initialized)
  std::map<std::string, double> counters;       ///< estimator-specific (e.g. mean tracked features)
  std::map<std::string, double> timings_ms;     ///< mean wall time per stage [ms]
};

class Estimator {
 public:
  virtual ~Estimator() = default;

  virtual std::string name() const = 0;
  virtual void feedImu(const ImuSample& sample) = 0;
  virtual void feedFrame(const FrameInput& frame) = 0;

  /// Initializes from a known state (ground truth), for benchmarking. Must be
  /// called before the first frame; diagnostics flag it.
  virtual void initializeFromState(const ImuState& state) = 0;

  /// Latest state; nullopt until initialized.
  virtual std::optional<ImuState> currentState() const = 0;
  /// Body poses at every frame fed since initialization (camera timestamps).
  virtual const Trajectory& trajectory() const = 0;
  virtual EstimatorDiagnostics diagnostics() const = 0;
};

}  // namespace ssf
