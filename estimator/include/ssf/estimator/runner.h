#pragma once
// Drives any Estimator over a recorded sequence in time order (DESIGN §1). It
// knows nothing of the estimator's kind, nor of file formats: callers hand it
// IMU samples, the frame list and a function that loads pixels on demand.
#include <cstddef>
#include <functional>
#include <optional>
#include <vector>

#include "ssf/estimator/estimator.h"

namespace ssf {

struct FrameSlot {
  TimestampNs t_ns = 0;      ///< [ns] camera clock
  std::size_t index = 0;     ///< index in the clean sequence
  bool present = true;       ///< false: the frame is missing (the estimator gets an empty image)
};

struct RunnerInput {
  std::vector<ImuSample> imu;                           ///< strictly increasing t_ns
  std::vector<FrameSlot> frames;                        ///< strictly increasing t_ns
  std::function<Image(const FrameSlot&)> load_image;    ///< called once per present frame
  /// Body state at a time, for ground-truth initialization; empty = not available.
  std::function<std::optional<ImuState>(TimestampNs)> ground_truth_state;
};

struct RunnerOptions {
  bool initialize_from_ground_truth = false;  ///< benchmarking: start from the true state at the first frame
  /// Called after each frame (done, total).
  std::function<void(std::size_t, std::size_t)> progress;
};

struct RunResult {
  Trajectory trajectory;
  /// currentState() after each frame once initialized: the estimate at that moment
  /// (filtered, not smoothed by later frames), with velocity and biases.
  std::vector<ImuState> states;
  EstimatorDiagnostics diagnostics;
  double wall_time_s = 0.0;      ///< [s] the whole run
};

/// Throws std::invalid_argument for unordered input or when ground-truth
/// initialization is asked for but no state is available at the first frame.
RunResult runEstimator(Estimator& estimator, const RunnerInput& input, const RunnerOptions& options = {});

}  // namespace ssf
