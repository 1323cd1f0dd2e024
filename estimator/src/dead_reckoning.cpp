#include "ssf/estimator/dead_reckoning.h"

#include <algorithm>

namespace ssf {

ImuDeadReckoning::ImuDeadReckoning(DeadReckoningOptions options) : options_(std::move(options)) {}

void ImuDeadReckoning::initializeFromState(const ImuState& state) {
  state_ = state;
  diagnostics_.initialized_from_ground_truth = true;
  diagnostics_.initialized_at_ns = state.t_ns;
}

void ImuDeadReckoning::feedImu(const ImuSample& sample) {
  ++diagnostics_.imu_samples;
  buffer_.push_back(sample);
  if (!state_) {
    // Keep only the static-initialization window while waiting.
    const double keep_s = options_.static_init.window_s + 0.1;
    const auto stale = std::find_if(buffer_.begin(), buffer_.end(), [&](const ImuSample& s) {
      return nsToSeconds(sample.t_ns - s.t_ns) <= keep_s;
    });
    buffer_.erase(buffer_.begin(), stale);
  }
}

void ImuDeadReckoning::feedFrame(const FrameInput& frame) {
  ++diagnostics_.frames;
  if (frame.image.empty()) ++diagnostics_.frames_missing;
  const TimestampNs t_imu = frame.t_ns + options_.time_offset_ns;
  if (!state_) {
    const StaticInitResult init = initializeStatic(buffer_, options_.static_init);
    if (!init.state) return;
    state_ = init.state;
    diagnostics_.initialized_at_ns = state_->t_ns;
  }
  if (t_imu < state_->t_ns) return;  // frame before the initialization instant
  if (buffer_.empty() || buffer_.back().t_ns < t_imu || buffer_.front().t_ns > state_->t_ns) {
    diagnostics_.failures.push_back({frame.t_ns, "IMU does not cover the interval up to the frame"});
    return;
  }
  state_ = propagate(*state_, buffer_, t_imu, options_.noise);
  trajectory_.push_back({frame.t_ns, state_->pose()});
  // Drop samples no longer needed: keep the last one at or before the state time.
  const auto keep = std::upper_bound(buffer_.begin(), buffer_.end(), state_->t_ns,
                                     [](TimestampNs t, const ImuSample& s) { return t < s.t_ns; });
  if (keep != buffer_.begin()) buffer_.erase(buffer_.begin(), keep - 1);
}

}  // namespace ssf
