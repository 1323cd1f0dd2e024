#include "ssf/estimator/msckf_estimator.h"

#include <algorithm>

namespace ssf {
namespace {

double elapsedMs(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

/// The longest window a start of this mode looks at [s].
double startWindowS(const MsckfEstimatorOptions& o) {
  return std::max(triesStatic(o.initialization) ? o.static_init.window_s : 0.0,
                  triesDynamic(o.initialization) ? o.dynamic_init.window_s : 0.0);
}

}  // namespace

MsckfEstimator::MsckfEstimator(MsckfEstimatorOptions options, FeatureFrontend frontend,
                               std::shared_ptr<RelativePoseSource> relative_poses)
    : options_(std::move(options)),
      frontend_(std::move(frontend)),
      relative_poses_(std::move(relative_poses)),
      filter_(options_.filter) {}

void MsckfEstimator::initializeFromState(const ImuState& state) {
  // The known state is the IMU state; calibration priors (extrinsic, td) stay as configured.
  const MsckfInitialStd& known = options_.filter.known_state_initial_std;
  MsckfInitialStd start = options_.filter.initial_std;
  start.attitude_rad = known.attitude_rad;
  start.yaw_rad = known.yaw_rad;
  start.position_m = known.position_m;
  start.velocity_mps = known.velocity_mps;
  start.gyro_bias_radps = known.gyro_bias_radps;
  start.accel_bias_mps2 = known.accel_bias_mps2;
  filter_.initialize(state, start);
  diagnostics_.initialized_from_ground_truth = true;
  diagnostics_.initialized_at_ns = state.t_ns;
}

void MsckfEstimator::feedImu(const ImuSample& sample) {
  ++diagnostics_.imu_samples;
  filter_.feedImu(sample);
  if (relative_poses_) relative_poses_->feedImu(sample);
  if (!filter_.initialized()) {
    init_buffer_.push_back(sample);
    const double keep_s = startWindowS(options_) + 0.1;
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
  std::optional<RelativePoseMeasurement> relative_pose;
  if (relative_poses_) {
    // Every frame, missing ones included: the source keeps its own pairing and state.
    const auto start = std::chrono::steady_clock::now();
    relative_pose = relative_poses_->feedFrame(frame);
    relative_pose_ms_ += elapsedMs(start);
    ++relative_pose_calls_;
  }
  if (!filter_.initialized()) {
    // Frames of the start window: the visual stillness check, the dynamic problem.
    if (!missing) init_frames_.emplace_back(frame.t_ns, observations);
    const double window_s = startWindowS(options_);
    while (!init_frames_.empty() && nsToSeconds(frame.t_ns - init_frames_.front().first) > window_s) init_frames_.pop_front();
    if (!tryToInitialize()) return;
  }
  pending_.push_back({frame.t_ns, std::move(observations), missing, std::move(relative_pose)});
  processPending();
}

bool MsckfEstimator::tryToInitialize() {
  const bool started = (options_.initialization != InitializationMode::kDynamic && tryStaticInit()) ||
                       (options_.initialization != InitializationMode::kStatic && tryDynamicInit());
  if (!started) return false;
  init_frames_.clear();
  init_buffer_.clear();
  diagnostics_.initialized_at_ns = filter_.state().imu.t_ns;
  return true;
}

bool MsckfEstimator::tryStaticInit() {
  const StaticInitResult init = initializeStatic(init_buffer_, options_.static_init);
  if (!init.state) {
    diagnostics_.not_started_reason = "static start: " + init.reason;
    return false;
  }
  // Only the frames of the still window (the buffer may span the longer dynamic one).
  std::size_t first = 0;
  const TimestampNs last = init_frames_.empty() ? 0 : init_frames_.back().first;
  while (first < init_frames_.size() && nsToSeconds(last - init_frames_[first].first) > options_.static_init.window_s) ++first;
  if (init_frames_.size() - first >= 2) {
    const std::string moving = visualMotionReason(init_frames_[first].second, init_frames_.back().second,
                                                  options_.filter.focal_length_px, options_.static_init);
    if (!moving.empty()) {
      ++static_init_rejected_visually_;
      diagnostics_.not_started_reason = "static start: " + moving;
      return false;
    }
  }
  filter_.initialize(*init.state);
  diagnostics_.not_started_reason.clear();
  return true;
}

bool MsckfEstimator::tryDynamicInit() {
  const TimestampNs td_ns = options_.filter.time_offset_ns;
  std::vector<DynamicInitFrame> frames;
  for (const auto& [t_ns, observations] : init_frames_) frames.push_back({t_ns + td_ns, observations});
  const DynamicInitResult init = initializeDynamic(init_buffer_, frames, options_.filter.T_B_C,
                                                   options_.filter.focal_length_px, options_.dynamic_init);
  if (!init.state) {
    diagnostics_.not_started_reason = "dynamic start: " + init.reason;
    return false;
  }
  MsckfInitialStd start = options_.filter.initial_std;
  start.attitude_rad = options_.dynamic_init.attitude_std_rad;
  start.velocity_mps = options_.dynamic_init.velocity_std_mps;
  filter_.initialize(*init.state, start);
  initialized_dynamically_ = true;
  diagnostics_.start = "dynamic";
  diagnostics_.not_started_reason.clear();
  return true;
}

void MsckfEstimator::processPending() {
  while (filter_.initialized() && !pending_.empty() && filter_.imuCovers(pending_.front().t_ns)) {
    const PendingFrame frame = std::move(pending_.front());
    pending_.pop_front();
    const auto start = std::chrono::steady_clock::now();
    const MsckfFrameReport report = filter_.feedFrame(frame.t_ns, frame.observations, frame.missing);
    if (frame.relative_pose && report.cloned && !report.diverged) {
      const RelativePoseUpdateResult update = filter_.feedRelativePose(*frame.relative_pose);
      relative_pose_applied_ += update.outcome == RelativePoseOutcome::kApplied ? 1 : 0;
      relative_pose_rejected_ += update.outcome == RelativePoseOutcome::kRejectedGate ? 1 : 0;
      relative_pose_skipped_ += update.outcome == RelativePoseOutcome::kNoClones || update.outcome == RelativePoseOutcome::kInvalid ? 1 : 0;
    } else if (frame.relative_pose) {
      ++relative_pose_skipped_;
    }
    filter_ms_ += elapsedMs(start);
    ++filter_calls_;
    if (relative_poses_ && filter_.failures().size() > failures_seen_) {
      // The filter re-initialized: the source's recurrent state belongs to the old run.
      failures_seen_ = filter_.failures().size();
      relative_poses_->reset();
    }
    if (!report.processed) continue;
    features_observed_ += static_cast<double>(frame.observations.size());
    features_used_ += report.features_used;
    features_rejected_ += report.features_rejected_gate;
    features_failed_triangulation_ += report.features_failed_triangulation;
    nis_used_ += report.nis_used;
    nis_dof_ += report.nis_dof;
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
  d.counters["mean_features_failed_triangulation"] = features_failed_triangulation_ / frames;
  // Filter consistency: about 1 for a consistent filter (a little less, the gate cuts the tail).
  if (nis_dof_ > 0.0) d.counters["nis_per_dof"] = nis_used_ / nis_dof_;
  d.counters["imu_samples_dropped"] = static_cast<double>(filter_.droppedImuSamples());
  d.counters["failures"] = static_cast<double>(filter_.failures().size());
  if (options_.filter.zero_velocity.enabled) d.counters["zero_velocity_frames"] = static_cast<double>(filter_.zeroVelocityFrames());
  d.counters["static_init_rejected_visually"] = static_cast<double>(static_init_rejected_visually_);
  if (options_.initialization != InitializationMode::kStatic) {
    d.counters["initialized_dynamically"] = initialized_dynamically_ ? 1.0 : 0.0;
  }
  if (frontend_calls_ > 0) d.timings_ms["frontend"] = frontend_ms_ / static_cast<double>(frontend_calls_);
  if (filter_calls_ > 0) d.timings_ms["filter"] = filter_ms_ / static_cast<double>(filter_calls_);
  if (relative_poses_) {
    d.counters["relative_pose_applied"] = static_cast<double>(relative_pose_applied_);
    d.counters["relative_pose_rejected_gate"] = static_cast<double>(relative_pose_rejected_);
    d.counters["relative_pose_skipped"] = static_cast<double>(relative_pose_skipped_);
    if (relative_pose_calls_ > 0) d.timings_ms["relative_pose_source"] = relative_pose_ms_ / static_cast<double>(relative_pose_calls_);
  }
  return d;
}

}  // namespace ssf
