#include "ssf/evaluation/frame_baselines.h"

#include <algorithm>

#include "ssf/estimator/imu_propagation.h"

namespace ssf::evaluation {

std::vector<RelativeMotionEstimate> constantVelocityPredictions(
    const std::vector<std::optional<SE3>>& ground_truth_relative) {
  std::vector<RelativeMotionEstimate> predicted(ground_truth_relative.size());
  for (std::size_t k = 1; k < ground_truth_relative.size(); ++k) {
    if (ground_truth_relative[k - 1]) predicted[k] = RelativeMotionEstimate::fromPose(*ground_truth_relative[k - 1]);
  }
  return predicted;
}

std::vector<RelativeMotionEstimate> gyroIntegrationPredictions(const std::vector<ImuSample>& imu,
                                                               const std::vector<TimestampNs>& frame_times_imu_ns) {
  std::vector<RelativeMotionEstimate> predicted(frame_times_imu_ns.size() > 1 ? frame_times_imu_ns.size() - 1 : 0);
  const auto before = [](const ImuSample& s, TimestampNs t) { return s.t_ns < t; };
  const ImuNoise noise;  // propagate() needs one; the mean alone is used
  for (std::size_t k = 0; k < predicted.size(); ++k) {
    const TimestampNs t0 = frame_times_imu_ns[k], t1 = frame_times_imu_ns[k + 1];
    // The samples that bracket [t0, t1]: the last one at or before t0 to the first at or after t1.
    auto first = std::lower_bound(imu.begin(), imu.end(), t0, before);
    if (first == imu.end() || first->t_ns > t0) {
      if (first == imu.begin()) continue;
      --first;
    }
    auto last = std::lower_bound(first, imu.end(), t1, before);
    if (last == imu.end()) continue;
    const std::vector<ImuSample> window(first, last + 1);
    ImuState start;  // identity attitude at t0, zero biases: the result is R_{B(k-1) B(k)}
    start.t_ns = t0;
    predicted[k].q_prev_curr = propagate(start, window, t1, noise).q_W_B;
  }
  return predicted;
}

}  // namespace ssf::evaluation
