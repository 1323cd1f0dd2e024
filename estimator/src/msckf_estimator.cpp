#include "ssf/estimator/msckf_estimator.h"

#include <algorithm>

namespace ssf {
namespace {

double elapsedMs(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

MsckfEstimator::MsckfEstimator(MsckfEstimatorOptions options, FeatureFrontend frontend)
    : options_(std::move(options)), frontend_(std::move(frontend)), filter_(options_.filter) {}

void MsckfEstimator::initializeFromState(const ImuState& state) {
  filter_.initialize(state);
  diagnostics_.initialized_from_ground_truth = true;
  diagnostics_.initialized_at_ns = state.t_ns;
}

void MsckfEstimator::feedImu(const ImuSample& sample) {
  ++diagnostics_.imu_samples;
  filter_.feedImu(sample);
  if (!filter_.initialized()) {
    init_buffer_.push_back(sample);
    const double keep_s = options_.static_init.window_s + 0.1;
    const auto stale = std::find_if(init_buffer_.begin(), init_buffer_.end(),
                                    [&](const ImuSample& s) { return nsToSeconds(sample.t_ns - s.t_ns) <= keep_s; });
    init_buffer_.erase(init_buffer_.begin(), stale);
  }
  processPending();
}

void MsckfEstimator::feedFrame(const FrameInput& frame) {
  ++diagnostics_.frames;
  const bool missing = frame.image.empty();
  if (missing) ++diagnostics_.frames_missing;
  FrameObservations observations;
  if (!missing && frontend_) {
    const auto start = std::chrono::steady_clock::now();
    observations = frontend_(frame);
    frontend_ms_ += elapsedMs(start);
    ++frontend_calls_;
  }
  if (!filter_.initialized()) {
    const StaticInitResult init = initializeStatic(init_buffer_, options_.static_init);
    if (!init.state) return;
    filter_.initialize(*init.state);
    init_buffer_.clear();
    diagnostics_.initialized_at_ns = init.state->t_ns;
  }
  pending_.push_back({frame.t_ns, std::move(observations), missing});
  processPending();
}

void MsckfEstimator::processPending() {
  while (filter_.initialized() && !pending_.empty() && filter_.imuCovers(pending_.front().t_ns)) {
    const PendingFrame frame = std::move(pending_.front());
    pending_.pop_front();
    const auto start = std::chrono::steady_clock::now();
    const MsckfFrameReport report = filter_.feedFrame(frame.t_ns, frame.observations, frame.missing);
    filter_ms_ += elapsedMs(start);
    ++filter_calls_;
    if (!report.processed) continue;
    features_observed_ += static_cast<double>(frame.observations.size());
    features_used_ += report.features_used;
    features_rejected_ += report.features_rejected_gate;
    trajectory_.push_back({frame.t_ns, filter_.state().imu.pose()});
  }
}

std::optional<ImuState> MsckfEstimator::currentState() const {
  if (!filter_.initialized()) return std::nullopt;
  return filter_.state().imu;
}

EstimatorDiagnostics MsckfEstimator::diagnostics() const {
  EstimatorDiagnostics d = diagnostics_;
  d.failures = filter_.failures();
  const double frames = std::max<double>(1.0, static_cast<double>(trajectory_.size()));
  d.counters["mean_features_observed"] = features_observed_ / frames;
  d.counters["mean_features_used"] = features_used_ / frames;
  d.counters["mean_features_rejected_gate"] = features_rejected_ / frames;
  d.counters["imu_samples_dropped"] = static_cast<double>(filter_.droppedImuSamples());
  d.counters["failures"] = static_cast<double>(filter_.failures().size());
  if (frontend_calls_ > 0) d.timings_ms["frontend"] = frontend_ms_ / static_cast<double>(frontend_calls_);
  if (filter_calls_ > 0) d.timings_ms["filter"] = filter_ms_ / static_cast<double>(filter_calls_);
  return d;
}

}  // namespace ssf
