// The frame flow of the sliding window: buffering, start, and one frame's way through
// prediction, the learned gate, the solve and the marginalization. The stages live in
// sliding_window_*.cpp beside this file.
#include "ssf/estimator/optimizer/sliding_window_estimator.h"

#include <chrono>
#include <stdexcept>

#include "sliding_window_problem.h"
#include "sliding_window_state.h"
#include "ssf/estimator/imu_propagation.h"
#include "ssf/core/chi_square.h"
#include "ssf/estimator/optimizer/learned_rotation_consistency.h"
#include "ssf/estimator/optimizer/learned_translation_whiteness.h"
#include "ssf/estimator/optimizer/robust_loss.h"

namespace ssf::optimizer {
namespace {

void validate(const SlidingWindowOptions& options) {
  if (const auto problem = findOptionsProblem(options)) {
    throw std::invalid_argument("sliding window options: " + problem->key + " " + problem->problem);
  }
}

}  // namespace

SlidingWindowEstimator::SlidingWindowEstimator(SlidingWindowOptions options, std::shared_ptr<RelativePoseSource> learned,
                                               FeatureFrontend frontend)
    : options_(std::move(options)),
      learned_(std::move(learned)),
      frontend_(std::move(frontend)),
      pose_manifold_(std::make_unique<PoseManifold>()),
      zero_velocity_(options_.zero_velocity) {
  validate(options_);
  imu_gate_chi2_ = options_.imu_gate_confidence > 0.0 ? chiSquareQuantile(options_.imu_gate_confidence, kImuErrorDim) : 0.0;
  learned_loss_ = makeLossFunction(options_.learned.loss);
  if (usesLearnedBias() && options_.learned.translation_bias_whiteness_frames > 0) {
    translation_whiteness_ = std::make_unique<LearnedTranslationWhiteness>(
        options_.learned.translation_bias_whiteness_frames, options_.learned.translation_bias_whiteness_min_samples);
  }
  if (options_.learned.rotation_consistency_frames > 0) {
    rotation_consistency_ = std::make_unique<LearnedRotationConsistency>(options_.learned.rotation_consistency_frames,
                                                                         options_.learned.rotation_consistency_min_samples);
  }
  visual_loss_ = makeLossFunction(options_.visual.loss);
}

SlidingWindowEstimator::~SlidingWindowEstimator() = default;

std::string SlidingWindowEstimator::name() const {
  if (!options_.name.empty()) return options_.name;
  switch (options_.mode) {
    case SlidingWindowMode::kHybrid: return "hybrid";
    case SlidingWindowMode::kClassical: return "optimizer-classical";
    case SlidingWindowMode::kFull: return "optimizer-full";
  }
  return "sliding-window";
}

bool SlidingWindowEstimator::usesLearned() const { return options_.mode != SlidingWindowMode::kClassical; }
bool SlidingWindowEstimator::usesVisual() const { return options_.mode != SlidingWindowMode::kHybrid; }

void SlidingWindowEstimator::initializeFromState(const ImuState& state) {
  init_state_ = state;
  initialized_from_static_ = false;
  diagnostics_.initialized_from_ground_truth = true;
}

void SlidingWindowEstimator::feedFrame(const FrameInput& frame) {
  ++diagnostics_.frames;
  PendingFrame pending;
  pending.t_cam_ns = frame.t_ns;
  pending.index = frame.index;
  pending.image_missing = frame.image.empty();
  if (pending.image_missing) ++diagnostics_.frames_missing;
  if (!pending.image_missing && frontend_ && usesVisual()) {
    const auto start = std::chrono::steady_clock::now();
    pending.observations = frontend_(frame);   // also before initialization, so tracks persist
    stats_.frontend_ms += elapsedMs(start);
    ++stats_.frontend_calls;
  }
  if (learned_ && usesLearned()) {
    const auto start = std::chrono::steady_clock::now();
    pending.learned = learned_->feedFrame(frame);
    stats_.learned_ms += elapsedMs(start);
    ++stats_.learned_calls;
    if (pending.learned) learned_log_.push_back(*pending.learned);
  }
  if (window_.empty() && pending_.empty() && !init_state_ && !tryToStart(pending)) return;  // no pose yet
  pending_.push_back(std::move(pending));
  processPending();
}

void SlidingWindowEstimator::processPending() {
  const TimestampNs td_ns = options_.time_offset_ns;
  while (!pending_.empty() && imuCovers(pending_.front().t_cam_ns + td_ns)) {
    processFrame(pending_.front());   // by reference: processFrame never touches pending_
    pending_.pop_front();
  }
}

void SlidingWindowEstimator::processFrame(const PendingFrame& frame) {
  const TimestampNs t_imu_ns = frame.t_cam_ns + options_.time_offset_ns;
  if (window_.empty()) {
    startFromInitialState(frame, t_imu_ns);
    return;
  }
  WindowFrame& prev = *window_.back();
  if (t_imu_ns <= prev.t_imu_ns) {
    ++stats_.frames_skipped;
    return;
  }
  std::unique_ptr<WindowFrame> next = newFrame(frame, t_imu_ns);
  if (const std::optional<std::string> error = predict(prev, *next)) {
    recoverFromFailure(frame, *error);
    return;
  }
  const bool learned_valid = learnedMeasuresPair(frame.learned, prev);
  if (usesLearnedBias()) propagateLearnedBias(prev, *next, frame.learned, learned_valid);
  if (learned_valid) attachLearned(prev, *next, *frame.learned);
  const std::optional<std::string> divergence = learnedDivergence();
  const bool finite_prediction = finiteState(*next);
  if (options_.zero_velocity.enabled && !frame.image_missing && finite_prediction) {
    next->still = stillSince(prev, *next, frame.observations);
  }
  addObservations(*next, frame.observations);
  window_.push_back(std::move(next));
  if (!finite_prediction) {
    recoverFromFailure(frame, "non-finite IMU prediction");
  } else if (divergence) {
    recoverFromDivergence(frame, prev, *divergence);
  } else {
    optimizeWindow(frame);
  }
}

void SlidingWindowEstimator::startFromInitialState(const PendingFrame& frame, TimestampNs t_imu_ns) {
  if (!init_state_) return;
  ImuState state = *init_state_;
  if (state.t_ns < t_imu_ns) {
    try {
      state = propagate(state, imu_, t_imu_ns, options_.imu_noise);
    } catch (const std::invalid_argument&) {
      // The buffer does not reach back to the state's time: take it as the frame's.
    }
  }
  state.t_ns = t_imu_ns;
  InitialStdOptions dynamic_std = options_.initial_std;
  dynamic_std.attitude_rad = options_.dynamic_init.attitude_std_rad;
  dynamic_std.velocity_mps = options_.dynamic_init.velocity_std_mps;
  startWindow(state, frame, 1.0, initialized_from_static_, initialized_dynamically_ ? &dynamic_std : nullptr);
  init_state_.reset();
  recordPose(frame);
}

std::unique_ptr<WindowFrame> SlidingWindowEstimator::newFrame(const PendingFrame& frame, TimestampNs t_imu_ns) {
  auto window_frame = std::make_unique<WindowFrame>();
  window_frame->id = next_frame_id_++;
  window_frame->t_cam_ns = frame.t_cam_ns;
  window_frame->t_imu_ns = t_imu_ns;
  window_frame->index = frame.index;
  window_frame->image_missing = frame.image_missing;
  return window_frame;
}

void SlidingWindowEstimator::optimizeWindow(const PendingFrame& frame) {
  WindowResiduals residuals;   // alive through the marginalization
  if (const std::optional<std::string> failure = solveGated(frame.observations.size(), residuals)) {
    recoverFromFailure(frame, *failure);
    return;
  }
  last_good_ = frameState(*window_.back());
  if (usesVisual()) rejectOutlierTracks();
  if (static_cast<int>(window_.size()) > options_.window_size) {
    const auto start = std::chrono::steady_clock::now();
    marginalizeOldest(residuals.residuals);
    stats_.marginalization_ms += elapsedMs(start);
  }
  recordPose(frame);
}

void SlidingWindowEstimator::startWindow(const ImuState& state, const PendingFrame& frame, double std_inflation,
                                         bool static_start, const InitialStdOptions* start_std) {
  window_.clear();
  tracks_.clear();
  prior_.reset();
  starved_frames_ = 0;
  zero_velocity_.reset();
  std::unique_ptr<WindowFrame> first = newFrame(frame, frame.t_cam_ns + options_.time_offset_ns);
  first->setPose(state.pose());
  first->v() = state.v_W;
  first->bg() = state.gyro_bias;
  first->ba() = state.accel_bias;
  first->bias_alpha = learnedBiasAlpha();
  if (frame.learned) first->bias_std = stationaryBiasStd(*frame.learned, first->bias_alpha);
  fixGauge(*first, std_inflation, static_start, start_std);
  addObservations(*first, frame.observations);
  window_.push_back(std::move(first));
  last_good_ = frameState(*window_.back());
  if (!diagnostics_.initialized_at_ns) diagnostics_.initialized_at_ns = window_.back()->t_imu_ns;
}

void SlidingWindowEstimator::fixGauge(WindowFrame& first, double std_inflation, bool static_start,
                                      const InitialStdOptions* start_std) {
  first.bias_prior = true;
  prior_ = makeGaugePrior(first, start_std ? *start_std : options_.initial_std, std_inflation, static_start);
}

void SlidingWindowEstimator::recordPose(const PendingFrame& frame) {
  trajectory_.push_back({frame.t_cam_ns, window_.back()->T_W_B()});
}

std::optional<ImuState> SlidingWindowEstimator::currentState() const {
  if (window_.empty()) return std::nullopt;
  return frameState(*window_.back());
}

}  // namespace ssf::optimizer
