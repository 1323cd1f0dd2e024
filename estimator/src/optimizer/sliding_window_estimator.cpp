#include "ssf/estimator/optimizer/sliding_window_estimator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <ceres/loss_function.h>
#include <ceres/normal_prior.h>
#include <ceres/problem.h>
#include <ceres/solver.h>

#include "ssf/estimator/imu_propagation.h"
#include "ssf/estimator/msckf_chi_square.h"
#include "ssf/estimator/optimizer/gauss_markov_factor.h"
#include "ssf/estimator/optimizer/imu_factor.h"
#include "ssf/estimator/optimizer/imu_preintegration.h"
#include "ssf/estimator/optimizer/learned_residual_weighting.h"
#include "ssf/estimator/optimizer/learned_rotation_consistency.h"
#include "ssf/estimator/optimizer/learned_translation_whiteness.h"
#include "ssf/estimator/optimizer/marginalization.h"
#include "ssf/estimator/optimizer/pose_manifold.h"
#include "ssf/estimator/optimizer/relative_pose_factor.h"
#include "ssf/estimator/optimizer/reprojection_factor.h"
#include "ssf/estimator/optimizer/robust_loss.h"
#include "ssf/estimator/so3.h"
#include "ssf/estimator/triangulation.h"

namespace ssf::optimizer {

struct SlidingWindowEstimator::WindowFrame {
  std::uint64_t id = 0;
  TimestampNs t_cam_ns = 0;
  TimestampNs t_imu_ns = 0;
  std::size_t index = 0;
  bool image_missing = false;
  std::array<double, kPoseSize> pose{};            ///< [p, q(x, y, z, w)]
  std::array<double, kSpeedBiasSize> speed_bias{};  ///< [v, bg, ba]
  // Factors from the previous window frame to this one (absent for the first).
  std::shared_ptr<ImuPreintegration> preintegration;
  std::unique_ptr<ImuFactor> imu_factor;
  std::unique_ptr<ceres::LossFunction> imu_loss;    ///< the information scale of a bridged IMU hole; else null
  bool imu_gap = false;
  bool imu_gated = false;   ///< the IMU factor failed its chi-square test (imu_loss scales it down)
  std::optional<RelativePoseMeasurement> learned;   ///< T_{B(prev) B(this)}
  std::optional<Eigen::Vector3d> learned_rotation_floor;   ///< [rad²] from the gyro check; nullopt: none yet
  Eigen::Vector3d p_predicted = Eigen::Vector3d::Zero();   ///< IMU prediction of the position, before the solve
  // The learned translation-bias state (LearnedResidualOptions::translation_bias_*), when enabled.
  std::array<double, 3> learned_bias{};            ///< b [m] in B(prev): the slow part of the network's error
  std::optional<Eigen::Vector3d> bias_std;         ///< stationary std of b [m] (from this pair's network σ)
  bool bias_prior = false;                         ///< the window's first b: N(0, bias_std²) (a start or a fallback)
  Eigen::Vector3d bias_alpha = Eigen::Vector3d::Zero();   ///< α per axis: the slow share of this pair's variance

  SE3 T_W_B() const {
    return SE3(Eigen::Quaterniond(pose[6], pose[3], pose[4], pose[5]), Eigen::Vector3d(pose[0], pose[1], pose[2]));
  }
  void setPose(const SE3& T) {
    Eigen::Map<Eigen::Vector3d>(pose.data()) = T.translation();
    Eigen::Map<Eigen::Vector4d>(pose.data() + 3) = T.rotation().coeffs();
  }
  Eigen::Map<Eigen::Vector3d> v() { return Eigen::Map<Eigen::Vector3d>(speed_bias.data()); }
  Eigen::Map<Eigen::Vector3d> bg() { return Eigen::Map<Eigen::Vector3d>(speed_bias.data() + 3); }
  Eigen::Map<Eigen::Vector3d> ba() { return Eigen::Map<Eigen::Vector3d>(speed_bias.data() + 6); }
  Eigen::Vector3d v() const { return Eigen::Vector3d(speed_bias[0], speed_bias[1], speed_bias[2]); }
  Eigen::Vector3d bg() const { return Eigen::Vector3d(speed_bias[3], speed_bias[4], speed_bias[5]); }
  Eigen::Vector3d ba() const { return Eigen::Vector3d(speed_bias[6], speed_bias[7], speed_bias[8]); }
};

struct SlidingWindowEstimator::Track {
  std::vector<std::pair<std::uint64_t, Eigen::Vector2d>> observations;  ///< (frame id, xy), increasing ids
  bool has_depth = false;
  double inverse_depth = 0.0;   ///< [1/m] along the anchor (first) observation's bearing
  bool in_problem = false;      ///< used by the last solve
};

namespace {

// Below this slow share an axis counts as white (α = 0, the state not in its factor): even
// a small slow state hides a velocity error of σ_b / Δt (measured on a white simulated
// network: a mean α of 0.03 still cost 1.8x RMSE). Its Gauss-Markov link keeps this share
// so that it stays well posed.
constexpr double kWhiteAxisShare = 0.05;

Eigen::Vector3d biasGain(const Eigen::Vector3d& alpha) {
  return (alpha.array() > 0.0).cast<double>().matrix();
}

double elapsedMs(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

void validate(const SlidingWindowOptions& options) {
  if (const auto problem = findOptionsProblem(options)) {
    throw std::invalid_argument("sliding window options: " + problem->key + " " + problem->problem);
  }
}

bool plausible(const ImuSample& s, const FailureDetectionOptions& f) {
  return s.gyro.allFinite() && s.accel.allFinite() && s.accel.norm() <= f.max_imu_accel_mps2 &&
         s.gyro.norm() <= f.max_imu_gyro_radps;
}

ceres::LinearSolverType toCeres(LinearSolverKind kind) {
  switch (kind) {
    case LinearSolverKind::kDenseSchur: return ceres::DENSE_SCHUR;
    case LinearSolverKind::kSparseSchur: return ceres::SPARSE_SCHUR;
    case LinearSolverKind::kDenseQr: return ceres::DENSE_QR;
    case LinearSolverKind::kSparseNormalCholesky: return ceres::SPARSE_NORMAL_CHOLESKY;
  }
  return ceres::DENSE_SCHUR;
}

}  // namespace

SlidingWindowEstimator::SlidingWindowEstimator(SlidingWindowOptions options, std::shared_ptr<RelativePoseSource> learned,
                                               FeatureFrontend frontend)
    : options_(std::move(options)),
      learned_(std::move(learned)),
      frontend_(std::move(frontend)),
      pose_manifold_(std::make_unique<PoseManifold>()) {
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
bool SlidingWindowEstimator::usesLearnedBias() const {
  return usesLearned() && options_.learned.translation_bias_correlation_frames > 0.0;
}

Eigen::Vector3d SlidingWindowEstimator::biasStd(const WindowFrame& frame) const {
  if (frame.bias_std) return *frame.bias_std;
  return stationaryBiasStd(RelativePoseMeasurement{}, frame.bias_alpha);   // the configured variance
}

Eigen::Vector3d SlidingWindowEstimator::stationaryBiasStd(const RelativePoseMeasurement& measurement,
                                                          const Eigen::Vector3d& alpha) const {
  // White axes (α = 0) keep the smallest share in their Gauss-Markov link.
  return learnedTranslationBiasStd(measurement, options_.learned, alpha.cwiseMax(kWhiteAxisShare));
}

Eigen::Vector3d SlidingWindowEstimator::learnedBiasAlpha() const {
  const double largest = options_.learned.translation_bias_fraction;
  const std::optional<Eigen::Vector3d> white = translation_whiteness_ ? translation_whiteness_->whiteShareUpperBound() : std::nullopt;
  if (!white) return Eigen::Vector3d::Constant(largest);
  Eigen::Vector3d alpha = (Eigen::Vector3d::Ones() - *white).cwiseMin(largest);
  for (int a = 0; a < 3; ++a) {
    if (alpha[a] < kWhiteAxisShare) alpha[a] = 0.0;
  }
  return alpha;
}

void SlidingWindowEstimator::initializeFromState(const ImuState& state) {
  init_state_ = state;
  initialized_from_static_ = false;
  diagnostics_.initialized_from_ground_truth = true;
}

void SlidingWindowEstimator::feedImu(const ImuSample& sample) {
  ++diagnostics_.imu_samples;
  if (!plausible(sample, options_.failure) || (!imu_.empty() && sample.t_ns <= imu_.back().t_ns)) {
    ++stats_.imu_dropped;  // never integrated; the hole is bridged like a dropout
    return;
  }
  imu_.push_back(sample);
  if (learned_ && usesLearned()) learned_->feedImu(sample);
  trimImuBuffer();
  processPending();
}

void SlidingWindowEstimator::trimImuBuffer() {
  TimestampNs keep_from;
  if (!window_.empty()) {
    keep_from = window_.back()->t_imu_ns;   // integration restarts at the newest frame
    if (!pending_.empty()) keep_from = std::min(keep_from, pending_.front().t_cam_ns);
  } else if (!pending_.empty()) {
    keep_from = pending_.front().t_cam_ns + secondsToNs(options_.time_offset_s) - secondsToNs(0.5);
    if (init_state_) keep_from = std::min(keep_from, init_state_->t_ns);
  } else {
    keep_from = imu_.back().t_ns - secondsToNs(options_.static_init.window_s + 0.2);
  }
  // Keep the last sample at or before keep_from (integration brackets with it).
  auto first_after = std::upper_bound(imu_.begin(), imu_.end(), keep_from,
                                      [](TimestampNs t, const ImuSample& s) { return t < s.t_ns; });
  if (first_after - imu_.begin() > 1) imu_.erase(imu_.begin(), first_after - 1);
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
  if (window_.empty() && pending_.empty() && !init_state_) {
    const StaticInitResult init = initializeStatic(imu_, options_.static_init);
    if (!init.state) return;   // not still yet: this frame gets no pose
    init_state_ = init.state;
    initialized_from_static_ = true;
  }
  pending_.push_back(std::move(pending));
  processPending();
}

bool SlidingWindowEstimator::imuCovers(TimestampNs t_imu_ns) const {
  return !imu_.empty() && imu_.back().t_ns >= t_imu_ns;
}

void SlidingWindowEstimator::processPending() {
  const TimestampNs td_ns = secondsToNs(options_.time_offset_s);
  while (!pending_.empty() && imuCovers(pending_.front().t_cam_ns + td_ns)) {
    processFrame(pending_.front());   // by reference: processFrame never touches pending_
    pending_.pop_front();
  }
}

ImuState SlidingWindowEstimator::frameState(const WindowFrame& frame) const {
  ImuState state;
  state.t_ns = frame.t_imu_ns;
  const SE3 T = frame.T_W_B();
  state.q_W_B = T.rotation();
  state.p_W_B = T.translation();
  state.v_W = frame.v();
  state.gyro_bias = frame.bg();
  state.accel_bias = frame.ba();
  return state;
}

void SlidingWindowEstimator::startWindow(const ImuState& state, const PendingFrame& frame, double std_inflation,
                                         bool static_start) {
  window_.clear();
  tracks_.clear();
  prior_.reset();
  starved_frames_ = 0;
  auto first = std::make_unique<WindowFrame>();
  first->id = next_frame_id_++;
  first->t_cam_ns = frame.t_cam_ns;
  first->t_imu_ns = frame.t_cam_ns + secondsToNs(options_.time_offset_s);
  first->index = frame.index;
  first->image_missing = frame.image_missing;
  first->setPose(state.pose());
  first->v() = state.v_W;
  first->bg() = state.gyro_bias;
  first->ba() = state.accel_bias;
  first->bias_prior = true;
  first->bias_alpha = learnedBiasAlpha();
  if (frame.learned) first->bias_std = stationaryBiasStd(*frame.learned, first->bias_alpha);

  // The gauge prior: r = diag(1/σ) (x ⊟ x0) on the first frame's two blocks.
  const InitialStdOptions& s = options_.initial_std;
  Eigen::Matrix<double, 15, 1> std_dev;
  std_dev << Eigen::Vector3d::Constant(s.position_m), Eigen::Vector3d::Constant(s.attitude_rad),
      Eigen::Vector3d::Constant(static_start ? s.static_velocity_mps : s.velocity_mps),
      Eigen::Vector3d::Constant(s.gyro_bias_radps), Eigen::Vector3d::Constant(s.accel_bias_mps2);
  LinearPrior prior;
  prior.blocks = {first->pose.data(), first->speed_bias.data()};
  prior.ambient_sizes = {kPoseSize, kSpeedBiasSize};
  prior.tangent_sizes = {kPoseTangentSize, kSpeedBiasSize};
  prior.is_pose = {true, false};
  prior.x0 = {Eigen::Map<const Eigen::VectorXd>(first->pose.data(), kPoseSize),
              Eigen::Map<const Eigen::VectorXd>(first->speed_bias.data(), kSpeedBiasSize)};
  prior.J = (std_inflation * std_dev).cwiseInverse().asDiagonal();
  prior.r0 = Eigen::VectorXd::Zero(15);
  prior_ = std::make_unique<MarginalizationPrior>(std::move(prior));

  addObservations(*first, frame.observations);
  window_.push_back(std::move(first));
  last_good_ = frameState(*window_.back());
  if (!diagnostics_.initialized_at_ns) diagnostics_.initialized_at_ns = window_.back()->t_imu_ns;
}

void SlidingWindowEstimator::addObservations(const WindowFrame& frame, const FrameObservations& observations) {
  for (const FeatureObservation& obs : observations) {
    if (outlier_ids_.count(obs.id) || !obs.xy.allFinite()) continue;
    tracks_[obs.id].observations.emplace_back(frame.id, obs.xy);
  }
  // Outlier ids that were not seen again have ended (track ids are never reused).
  if (!outlier_ids_.empty()) {
    std::unordered_set<std::uint64_t> seen;
    for (const FeatureObservation& obs : observations) {
      if (outlier_ids_.count(obs.id)) seen.insert(obs.id);
    }
    outlier_ids_ = std::move(seen);
  }
}

void SlidingWindowEstimator::recordPose(const PendingFrame& frame) {
  trajectory_.push_back({frame.t_cam_ns, window_.back()->T_W_B()});
}

void SlidingWindowEstimator::processFrame(const PendingFrame& frame) {
  const TimestampNs t_imu_ns = frame.t_cam_ns + secondsToNs(options_.time_offset_s);
  if (window_.empty()) {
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
    startWindow(state, frame, 1.0, initialized_from_static_);
    init_state_.reset();
    recordPose(frame);
    return;
  }

  WindowFrame& prev = *window_.back();
  if (t_imu_ns <= prev.t_imu_ns) {
    ++stats_.frames_skipped;
    return;
  }
  auto next = std::make_unique<WindowFrame>();
  next->id = next_frame_id_++;
  next->t_cam_ns = frame.t_cam_ns;
  next->t_imu_ns = t_imu_ns;
  next->index = frame.index;
  next->image_missing = frame.image_missing;

  // Preintegrate prev -> this at prev's bias; predict the new frame's state from it.
  auto preintegration = std::make_shared<ImuPreintegration>(prev.bg(), prev.ba(), options_.imu_noise);
  try {
    BridgedHoles holes;
    holes.max_gap_s = options_.max_imu_gap_s;
    holes.model = options_.imu_hole;
    integrateRange(*preintegration, imu_, prev.t_imu_ns, t_imu_ns, &holes);
  } catch (const std::invalid_argument& e) {
    recoverFromFailure(frame, std::string("IMU preintegration: ") + e.what());
    return;
  }
  // A hole in the samples (dropout, or implausible ones dropped) over this interval.
  TimestampNs largest_gap = 0;
  for (std::size_t i = 1; i < imu_.size(); ++i) {
    if (imu_[i].t_ns <= prev.t_imu_ns) continue;
    largest_gap = std::max(largest_gap, std::min(imu_[i].t_ns, t_imu_ns) - std::max(imu_[i - 1].t_ns, prev.t_imu_ns));
    if (imu_[i].t_ns >= t_imu_ns) break;
  }
  next->imu_gap = nsToSeconds(largest_gap) > options_.max_imu_gap_s;
  if (next->imu_gap) {
    ++stats_.imu_gaps;
    if (options_.imu_gap_information_scale < 1.0) {
      next->imu_loss = std::make_unique<ceres::ScaledLoss>(nullptr, options_.imu_gap_information_scale,
                                                           ceres::TAKE_OWNERSHIP);
    }
  }
  {
    const double dt = preintegration->deltaTime();
    const SE3 T_i = prev.T_W_B();
    const Eigen::Matrix3d R_i = T_i.rotationMatrix();
    const Eigen::Quaterniond q_j = T_i.rotation() * preintegration->deltaRotation();
    const Eigen::Vector3d p_j = T_i.translation() + prev.v() * dt + 0.5 * kGravityW * dt * dt +
                                R_i * preintegration->deltaPosition();
    next->setPose(SE3(q_j, p_j));
    next->p_predicted = p_j;
    next->v() = prev.v() + kGravityW * dt + R_i * preintegration->deltaVelocity();
    next->bg() = prev.bg();
    next->ba() = prev.ba();
  }
  // The frame's learned measurement belongs to this pair and is finite.
  const bool learned_valid = frame.learned && frame.learned->t_prev_ns == prev.t_cam_ns &&
                             frame.learned->T_prev_curr.translation().allFinite() &&
                             frame.learned->T_prev_curr.rotation().coeffs().allFinite();
  if (usesLearnedBias()) {
    const bool usable = learned_valid && frame.learned->variance.allFinite();
    if (translation_whiteness_) {
      // The network's error against the IMU prediction, where both measured the pair alone.
      std::optional<PairTranslationError> current;
      if (usable && !next->imu_gap && !frame.learned->imu_missing && !frame.learned->image_missing) {
        const Eigen::Vector3d t_imu = (prev.T_W_B().inverse() * next->T_W_B()).translation();
        current = PairTranslationError{next->id, frame.learned->T_prev_curr.translation() - t_imu,
                                       learnedTranslationBaseVariance(*frame.learned, options_.learned)};
        if (last_translation_error_ && last_translation_error_->frame_id == prev.id) {
          translation_whiteness_->add(current->error - last_translation_error_->error,
                                      current->variance + last_translation_error_->variance);
        }
      }
      last_translation_error_ = current;
    }
    next->bias_alpha = learnedBiasAlpha();
    const double phi = std::exp(-1.0 / options_.learned.translation_bias_correlation_frames);
    Eigen::Map<Eigen::Vector3d>(next->learned_bias.data()) = phi * Eigen::Map<const Eigen::Vector3d>(prev.learned_bias.data());
    next->bias_std = prev.bias_std;
    if (usable) next->bias_std = stationaryBiasStd(*frame.learned, next->bias_alpha);
    if (!prev.bias_std) prev.bias_std = next->bias_std;
  }
  next->preintegration = std::move(preintegration);
  if (learned_valid) {
    next->learned = frame.learned;
    if (rotation_consistency_) {
      // Only a complete IMU window measures the network's error; the floor applies to every pair.
      if (!next->imu_gap && !next->learned->imu_missing) {
        rotation_consistency_->add(
            so3::log(next->preintegration->deltaRotation().conjugate() * next->learned->T_prev_curr.rotation()));
      }
      next->learned_rotation_floor = rotation_consistency_->varianceFloor();
    }
    if (options_.learned.outlier_confidence > 0.0 && !next->imu_gap && !next->learned->imu_missing) {
      const bool consistent = learnedConsistentWithImu(prev, *next);
      recent_learned_failures_.push_back(!consistent);
      if (consistent || consecutive_learned_rejections_ >= options_.learned.outlier_max_consecutive) {
        consecutive_learned_rejections_ = 0;
      } else {
        ++consecutive_learned_rejections_;
        ++stats_.learned_rejected;
        next->learned.reset();
      }
    }
  }
  std::optional<std::string> divergence;
  if (options_.failure.learned_divergence_frames > 0) {
    while (recent_learned_failures_.size() > static_cast<std::size_t>(options_.failure.learned_divergence_frames)) {
      recent_learned_failures_.pop_front();
    }
    const auto failed = std::count(recent_learned_failures_.begin(), recent_learned_failures_.end(), true);
    if (failed >= options_.failure.learned_divergence_rejections) {
      divergence = std::to_string(failed) + " of the last " + std::to_string(recent_learned_failures_.size()) +
                   " learned measurements contradict the IMU prediction (divergence)";
    }
  }
  const bool finite_prediction = Eigen::Map<const Eigen::VectorXd>(next->pose.data(), kPoseSize).allFinite() &&
                                 Eigen::Map<const Eigen::VectorXd>(next->speed_bias.data(), kSpeedBiasSize).allFinite();
  const TimestampNs prev_t_cam_ns = prev.t_cam_ns;
  const Eigen::Quaterniond prev_q_W_B = prev.T_W_B().rotation();
  addObservations(*next, frame.observations);
  window_.push_back(std::move(next));
  if (!finite_prediction) {
    recoverFromFailure(frame, "non-finite IMU prediction");
    return;
  }
  if (divergence) {
    recent_learned_failures_.clear();
    // The diverged state's velocity is what went wrong: take the network's over this pair.
    std::optional<Eigen::Vector3d> v_W;
    if (frame.learned && frame.learned->t_prev_ns == prev_t_cam_ns && frame.learned->T_prev_curr.translation().allFinite()) {
      const double dt = nsToSeconds(frame.learned->t_curr_ns - frame.learned->t_prev_ns);
      if (dt > 0.0) v_W = prev_q_W_B * (frame.learned->T_prev_curr.translation() / dt);
    }
    recoverFromFailure(frame, *divergence, v_W);
    return;
  }

  std::vector<Residual> residuals;
  std::vector<std::unique_ptr<ceres::CostFunction>> owned_costs;   // alive through the marginalization
  std::optional<std::string> failure;
  try {
    SolveResult result = solve(residuals, owned_costs);
    if (usesVisual() && options_.visual.chi2_gating && result.features > 0 && !checkState() && gateVisual()) {
      residuals.clear();
      owned_costs.clear();
      result = solve(residuals, owned_costs);
      ++stats_.resolves;
    } else if (!usesVisual() && !checkState() && gateImu()) {
      // Hybrid: the learned poses contradict an IMU window (its images cannot).
      residuals.clear();
      owned_costs.clear();
      result = solve(residuals, owned_costs);
      ++stats_.resolves;
    }
    failure = checkState();
    if (!failure) failure = checkSolve(result, frame.observations.size());
  } catch (const std::exception& e) {
    failure = std::string("solver exception: ") + e.what();
  }
  if (failure) {
    recoverFromFailure(frame, *failure);
    return;
  }
  last_good_ = frameState(*window_.back());
  if (usesVisual()) rejectOutlierTracks();
  if (static_cast<int>(window_.size()) > options_.window_size) {
    const auto start = std::chrono::steady_clock::now();
    marginalizeOldest(residuals);
    stats_.marginalization_ms += elapsedMs(start);
  }
  recordPose(frame);
}

Vector6d SlidingWindowEstimator::learnedVariance(const WindowFrame& frame) const {
  const PairImu imu = imuMeasured(frame) ? PairImu::kMeasured : PairImu::kNotMeasured;
  Vector6d variance = effectiveLearnedVariance(*frame.learned, options_.learned, imu);
  if (frame.learned_rotation_floor) variance.tail<3>() = variance.tail<3>().cwiseMax(*frame.learned_rotation_floor);
  if (gyroMeasured(frame)) {
    variance.tail<3>() = variance.tail<3>().cwiseMax(
        Eigen::Vector3d::Constant(options_.learned.gyro_measured_rotation_variance));
  }
  return variance;
}

bool SlidingWindowEstimator::imuMeasured(const WindowFrame& frame) { return !frame.imu_gap && !frame.imu_gated; }

bool SlidingWindowEstimator::gyroMeasured(const WindowFrame& frame) const {
  return imuMeasured(frame) && options_.learned.gyro_measured_rotation_variance > 0.0;
}

bool SlidingWindowEstimator::learnedConsistentWithImu(const WindowFrame& prev, const WindowFrame& frame) const {
  // Residual of the learned factor at the prediction, in the factor's own tangent order.
  const SE3 T_i_j_predicted = prev.T_W_B().inverse() * frame.T_W_B();
  SE3 measured = frame.learned->T_prev_curr;
  if (usesLearnedBias()) {
    // The slow error the window expects on this pair (φ b of the previous frame).
    measured = SE3(measured.rotation(), measured.translation() - biasGain(frame.bias_alpha).cwiseProduct(
                                                                     Eigen::Map<const Eigen::Vector3d>(frame.learned_bias.data())));
  }
  const Vector6d error = (measured.inverse() * T_i_j_predicted).log();
  const auto& cov = frame.preintegration->covariance();
  const double dt = frame.preintegration->deltaTime();
  Vector6d variance = learnedVariance(frame);
  for (int a = 0; a < 3; ++a) {
    variance[a] += cov(PreintegrationIndex::kPosition + a, PreintegrationIndex::kPosition + a) +
                   std::pow(options_.learned.outlier_velocity_std_mps * dt, 2);
    variance[3 + a] += cov(PreintegrationIndex::kRotation + a, PreintegrationIndex::kRotation + a);
  }
  const double chi2 = (error.array().square() / variance.array()).sum();
  return std::isfinite(chi2) && chi2 <= chiSquareQuantile(options_.learned.outlier_confidence, 6);
}

bool SlidingWindowEstimator::triangulateTrack(Track& track) {
  const std::uint64_t front_id = window_.front()->id;
  std::vector<CameraObservation> views;
  views.reserve(track.observations.size());
  for (const auto& [frame_id, xy] : track.observations) {
    views.push_back({window_[frame_id - front_id]->T_W_B() * options_.T_B_C, xy});
  }
  const TriangulationResult result = triangulate(views, options_.visual.triangulation);
  if (!result.ok()) return false;
  const Eigen::Vector3d p_Ca = views.front().T_W_C.inverse() * result.p_W;
  if (!(p_Ca.z() > options_.visual.triangulation.min_depth_m)) return false;
  track.inverse_depth = 1.0 / p_Ca.z();
  track.has_depth = true;
  return true;
}

SlidingWindowEstimator::SolveResult SlidingWindowEstimator::solve(
    std::vector<Residual>& residuals, std::vector<std::unique_ptr<ceres::CostFunction>>& owned_costs) {
  const auto start = std::chrono::steady_clock::now();
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  auto add = [&](const ceres::CostFunction* cost, const ceres::LossFunction* loss, std::vector<double*> blocks,
                 std::uint64_t track_id = 0, bool visual = false) {
    problem.AddResidualBlock(const_cast<ceres::CostFunction*>(cost), const_cast<ceres::LossFunction*>(loss), blocks);
    residuals.push_back({cost, loss, std::move(blocks), track_id, visual});
  };

  for (auto& frame : window_) {
    problem.AddParameterBlock(frame->pose.data(), kPoseSize, pose_manifold_.get());
    problem.AddParameterBlock(frame->speed_bias.data(), kSpeedBiasSize);
    if (usesLearnedBias()) problem.AddParameterBlock(frame->learned_bias.data(), 3);
  }
  if (prior_) add(prior_.get(), nullptr, prior_->parameterBlocks());
  if (usesLearnedBias() && window_.front()->bias_prior) {
    const Eigen::Vector3d std_dev = biasStd(*window_.front());
    owned_costs.push_back(std::make_unique<ceres::NormalPrior>(ceres::Matrix(std_dev.cwiseInverse().asDiagonal()),
                                                               ceres::Vector::Zero(3)));
    add(owned_costs.back().get(), nullptr, {window_.front()->learned_bias.data()});
  }

  const RepropagationThresholds thresholds;
  for (std::size_t k = 1; k < window_.size(); ++k) {
    WindowFrame& prev = *window_[k - 1];
    WindowFrame& frame = *window_[k];
    if (frame.preintegration->biasChangeExceeds(prev.bg(), prev.ba(), thresholds)) {
      frame.preintegration->repropagate(prev.bg(), prev.ba());
      frame.imu_factor.reset();
      ++stats_.repropagations;
    }
    if (!frame.imu_factor) frame.imu_factor = std::make_unique<ImuFactor>(frame.preintegration);
    add(frame.imu_factor.get(), frame.imu_loss.get(),
        {prev.pose.data(), prev.speed_bias.data(), frame.pose.data(), frame.speed_bias.data()});
    if (frame.learned) {
      const Vector6d variance = learnedVariance(frame);
      {
        // Rotation entries only, which PairImu does not change.
        const Eigen::Vector3d predicted =
            effectiveLearnedVariance(*frame.learned, options_.learned, PairImu::kNotMeasured).tail<3>();
        if ((variance.tail<3>().array() > predicted.array()).any()) ++stats_.rotation_floored;
        if (gyroMeasured(frame)) ++stats_.gyro_measured_rotations;
        stats_.rotation_inflation_log += (variance.tail<3>().array() / predicted.array()).log().mean();
      }
      if (usesLearnedBias()) {
        owned_costs.push_back(std::make_unique<BiasedRelativePoseFactor>(
            frame.learned->T_prev_curr,
            RelativePoseFactor::sqrtInformationFromVariance(whiteLearnedVariance(variance, frame.bias_alpha)),
            biasGain(frame.bias_alpha)));
        stats_.bias_alpha_sum += frame.bias_alpha.mean();
        ++stats_.biased_factors;
        add(owned_costs.back().get(), learned_loss_.get(), {prev.pose.data(), frame.pose.data(), frame.learned_bias.data()});
      } else {
        owned_costs.push_back(std::make_unique<RelativePoseFactor>(frame.learned->T_prev_curr,
                                                                   RelativePoseFactor::sqrtInformationFromVariance(variance)));
        add(owned_costs.back().get(), learned_loss_.get(), {prev.pose.data(), frame.pose.data()});
      }
      ++stats_.learned_factors;
    }
    if (usesLearnedBias()) {
      owned_costs.push_back(
          GaussMarkovFactor::fromCorrelationTime(options_.learned.translation_bias_correlation_frames, biasStd(frame)));
      add(owned_costs.back().get(), nullptr, {prev.learned_bias.data(), frame.learned_bias.data()});
    }
  }

  std::size_t features = 0;
  if (usesVisual()) {
    // Tracks long enough, longest first, up to the budget.
    std::vector<std::pair<std::size_t, std::uint64_t>> candidates;
    for (auto& [id, track] : tracks_) {
      track.in_problem = false;
      if (static_cast<int>(track.observations.size()) >= options_.visual.min_track_length) {
        candidates.emplace_back(track.observations.size(), id);
      }
    }
    std::sort(candidates.begin(), candidates.end(), [](const auto& a, const auto& b) {
      return a.first != b.first ? a.first > b.first : a.second < b.second;
    });
    const double noise = options_.visual.pixel_noise_px / options_.visual.focal_length_px;
    const std::uint64_t front_id = window_.front()->id;
    for (const auto& candidate : candidates) {
      if (static_cast<int>(features) >= options_.visual.max_features) break;
      Track& track = tracks_.at(candidate.second);
      if (!track.has_depth && !triangulateTrack(track)) continue;
      const auto& [anchor_id, anchor_xy] = track.observations.front();
      double* anchor_pose = window_[anchor_id - front_id]->pose.data();
      // Every view must be valid at the start (in front of its camera): one invalid
      // residual at the initial point would fail the whole solve.
      std::vector<std::unique_ptr<ceres::CostFunction>> track_costs;
      bool valid = true;
      for (std::size_t o = 1; o < track.observations.size() && valid; ++o) {
        const auto& [frame_id, xy] = track.observations[o];
        track_costs.push_back(std::make_unique<InverseDepthReprojectionFactor>(anchor_xy, xy, options_.T_B_C, noise));
        const double* params[] = {anchor_pose, window_[frame_id - front_id]->pose.data(), &track.inverse_depth};
        Eigen::Vector2d r;
        valid = track_costs.back()->Evaluate(params, r.data(), nullptr) && r.allFinite();
      }
      if (!valid) {
        track.has_depth = false;   // re-triangulated at the next solve
        continue;
      }
      track.in_problem = true;
      ++features;
      for (std::size_t o = 1; o < track.observations.size(); ++o) {
        owned_costs.push_back(std::move(track_costs[o - 1]));
        add(owned_costs.back().get(), visual_loss_.get(),
            {anchor_pose, window_[track.observations[o].first - front_id]->pose.data(), &track.inverse_depth},
            candidate.second, true);
      }
    }
  }

  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = toCeres(options_.solver.linear_solver);
  // Without points there is nothing to eliminate: the banded pose/speed-bias system is
  // cheapest by sparse Cholesky (measured here: 15x less CPU than the dense solvers, whose
  // LAPACK is the generic reference one).
  if (features == 0) solver_options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver_options.max_num_iterations = options_.solver.max_iterations;
  solver_options.max_solver_time_in_seconds = options_.solver.max_solver_time_s;
  solver_options.num_threads = options_.solver.num_threads;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &problem, &summary);
  ++stats_.solves;
  stats_.iterations += summary.iterations.size();
  stats_.features += features;
  stats_.solve_ms += elapsedMs(start);
  if (summary.termination_type == ceres::FAILURE || !std::isfinite(summary.final_cost)) {
    throw std::runtime_error("solver failure: " + summary.message);
  }
  return {summary.final_cost, summary.num_residuals, features};
}

bool SlidingWindowEstimator::gateImu() {
  bool removed = false;
  // IMU windows the other factors contradict (misaligned, shifted, a burst of bias or noise):
  // down-weighted like a bridged hole.
  if (options_.imu_gate_ratio > 0.0 && window_.size() >= 5) {
    std::vector<std::pair<std::size_t, double>> chi2;   // (window index, whitened r²)
    for (std::size_t k = 1; k < window_.size(); ++k) {
      const WindowFrame& prev = *window_[k - 1];
      const WindowFrame& frame = *window_[k];
      if (frame.imu_gap || frame.imu_gated || !frame.imu_factor) continue;
      const double* params[] = {prev.pose.data(), prev.speed_bias.data(), frame.pose.data(), frame.speed_bias.data()};
      Eigen::Matrix<double, 15, 1> r;
      chi2.emplace_back(k, frame.imu_factor->Evaluate(params, r.data(), nullptr) && r.allFinite()
                               ? r.squaredNorm() : std::numeric_limits<double>::infinity());
    }
    if (chi2.size() >= 4) {
      std::vector<double> values;
      for (const auto& entry : chi2) values.push_back(entry.second);
      std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2), values.end());
      const double median = values[values.size() / 2];
      // Both tests: far above the window's typical factor, and inconsistent with its own
      // covariance (the median alone is ~1e-3 when the IMU determines the new state).
      const double threshold = std::max(options_.imu_gate_ratio * median, imu_gate_chi2_);
      for (const auto& [k, value] : chi2) {
        if (!(value <= threshold)) {
          WindowFrame& frame = *window_[k];
          frame.imu_gated = true;
          frame.imu_loss = std::make_unique<ceres::ScaledLoss>(nullptr, options_.imu_gated_information_scale, ceres::TAKE_OWNERSHIP);
          ++stats_.gated_imu;
          removed = true;
        }
      }
    }
  }
  return removed;
}

bool SlidingWindowEstimator::gateVisual() {
  const std::uint64_t front_id = window_.front()->id;
  const double noise = options_.visual.pixel_noise_px / options_.visual.focal_length_px;
  const double view_threshold = chiSquareQuantile(options_.visual.chi2_confidence, 2);
  struct TrackChi2 {
    std::uint64_t id;
    std::vector<std::pair<std::uint64_t, double>> views;   ///< (frame id, whitened r²), non-anchor views
  };
  std::vector<TrackChi2> gated;
  std::unordered_map<std::uint64_t, std::pair<int, int>> per_frame;   ///< frame id -> (failing, total)
  for (const auto& [id, track] : tracks_) {
    if (!track.in_problem) continue;
    TrackChi2 entry{id, {}};
    const auto& [anchor_id, anchor_xy] = track.observations.front();
    const double* anchor_pose = window_[anchor_id - front_id]->pose.data();
    for (std::size_t o = 1; o < track.observations.size(); ++o) {
      const auto& [frame_id, xy] = track.observations[o];
      const InverseDepthReprojectionFactor factor(anchor_xy, xy, options_.T_B_C, noise);
      const double* params[] = {anchor_pose, window_[frame_id - front_id]->pose.data(), &track.inverse_depth};
      Eigen::Vector2d r;
      const double r2 = factor.Evaluate(params, r.data(), nullptr) && r.allFinite() ? r.squaredNorm()
                                                                                 : std::numeric_limits<double>::infinity();
      entry.views.emplace_back(frame_id, r2);
      auto& counts = per_frame[frame_id];
      counts.first += r2 > view_threshold ? 1 : 0;
      ++counts.second;
    }
    gated.push_back(std::move(entry));
  }
  // Frames most of whose observations fail: the frame, not its tracks, is wrong.
  std::unordered_set<std::uint64_t> dropped_frames;
  for (const auto& [frame_id, counts] : per_frame) {
    if (counts.second >= options_.visual.frame_min_tracks &&
        counts.first > options_.visual.frame_outlier_fraction * counts.second) {
      dropped_frames.insert(frame_id);
    }
  }
  bool removed = gateImu();
  for (const TrackChi2& entry : gated) {
    double chi2 = 0.0;
    int views = 0;
    for (const auto& [frame_id, r2] : entry.views) {
      if (dropped_frames.count(frame_id)) continue;
      chi2 += r2;
      ++views;
    }
    if (views == 0) continue;
    if (chi2 > chiSquareQuantile(options_.visual.chi2_confidence, 2 * views - 1 > 0 ? 2 * views - 1 : 1)) {
      outlier_ids_.insert(entry.id);
      tracks_.erase(entry.id);
      ++stats_.gated_tracks;
      removed = true;
    }
  }
  for (std::uint64_t frame_id : dropped_frames) {
    ++stats_.gated_frames;
    removed = true;
    for (auto it = tracks_.begin(); it != tracks_.end();) {
      auto& obs = it->second.observations;
      const auto at = std::find_if(obs.begin(), obs.end(), [&](const auto& o) { return o.first == frame_id; });
      if (at != obs.end()) {
        if (at == obs.begin()) it->second.has_depth = false;   // a new anchor: triangulated again
        obs.erase(at);
      }
      it = obs.empty() ? tracks_.erase(it) : std::next(it);
    }
  }
  return removed;
}

std::optional<std::string> SlidingWindowEstimator::checkSolve(const SolveResult& result, std::size_t observed_features) {
  const FailureDetectionOptions& f = options_.failure;
  const WindowFrame& newest = *window_.back();
  if (window_.size() > 1) {
    const double jump = (Eigen::Vector3d(newest.pose[0], newest.pose[1], newest.pose[2]) - newest.p_predicted).norm();
    if (jump > f.max_position_jump_m) {
      return "position " + std::to_string(jump) + " m away from its IMU prediction exceeds the limit";
    }
  }
  if (result.residual_dims > 0) {
    const double mean_chi2 = 2.0 * result.final_cost / static_cast<double>(result.residual_dims);
    if (mean_chi2 > f.max_mean_chi2) return "mean chi-square " + std::to_string(mean_chi2) + " exceeds the limit";
  }
  if (usesVisual()) {
    const bool starved = static_cast<int>(observed_features) >= f.starvation_min_observed &&
                         static_cast<int>(result.features) < f.starvation_min_tracks;
    if (!starved) {
      starved_frames_ = 0;
    } else if (starved_frames_++ == 0) {
      good_before_starvation_ = last_good_;
    }
    if (starved_frames_ >= f.max_starved_frames) {
      starved_frames_ = 0;
      if (good_before_starvation_) last_good_ = good_before_starvation_;
      return std::to_string(f.max_starved_frames) + " frames whose features the state does not explain (visual-inertial divergence)";
    }
  }
  return std::nullopt;
}

std::optional<std::string> SlidingWindowEstimator::checkState() const {
  const FailureDetectionOptions& f = options_.failure;
  for (std::size_t k = 1; k < window_.size(); ++k) {
    // A velocity jump no platform makes: an IMU outlier the optimizer followed.
    const double dt = nsToSeconds(window_[k]->t_imu_ns - window_[k - 1]->t_imu_ns);
    const double acceleration = (window_[k]->v() - window_[k - 1]->v()).norm() / dt;
    if (acceleration > f.max_acceleration_mps2) {
      return "velocity jump of " + std::to_string(acceleration) + " m/s^2 exceeds the limit";
    }
  }
  for (const auto& frame : window_) {
    if (!Eigen::Map<const Eigen::VectorXd>(frame->pose.data(), kPoseSize).allFinite() ||
        !Eigen::Map<const Eigen::VectorXd>(frame->speed_bias.data(), kSpeedBiasSize).allFinite()) {
      return std::string("non-finite state");
    }
    if (frame->v().norm() > f.max_speed_mps) return "speed " + std::to_string(frame->v().norm()) + " m/s exceeds the limit";
    if (frame->bg().norm() > f.max_gyro_bias_radps) return std::string("gyroscope bias exceeds the limit");
    if (frame->ba().norm() > f.max_accel_bias_mps2) return std::string("accelerometer bias exceeds the limit");
  }
  return std::nullopt;
}

void SlidingWindowEstimator::rejectOutlierTracks() {
  const std::uint64_t front_id = window_.front()->id;
  const double noise = options_.visual.pixel_noise_px / options_.visual.focal_length_px;
  const double threshold = options_.visual.outlier_threshold_px / options_.visual.pixel_noise_px;  // whitened
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    Track& track = it->second;
    bool outlier = false;
    if (track.in_problem) {
      if (!(track.inverse_depth > 0.0) || 1.0 / track.inverse_depth < options_.visual.triangulation.min_depth_m) {
        outlier = true;
      }
      const auto& [anchor_id, anchor_xy] = track.observations.front();
      const double* anchor_pose = window_[anchor_id - front_id]->pose.data();
      for (std::size_t o = 1; o < track.observations.size() && !outlier; ++o) {
        const auto& [frame_id, xy] = track.observations[o];
        const InverseDepthReprojectionFactor factor(anchor_xy, xy, options_.T_B_C, noise);
        const double* params[] = {anchor_pose, window_[frame_id - front_id]->pose.data(), &track.inverse_depth};
        Eigen::Vector2d r;
        outlier = !factor.Evaluate(params, r.data(), nullptr) || r.norm() > threshold;
      }
    }
    if (outlier) {
      outlier_ids_.insert(it->first);
      ++stats_.outlier_tracks;
      it = tracks_.erase(it);
    } else {
      ++it;
    }
  }
}

void SlidingWindowEstimator::marginalizeOldest(const std::vector<Residual>& residuals) {
  WindowFrame& oldest = *window_.front();
  const bool with_features = usesVisual() && options_.visual.marginalize_features;
  Marginalizer marginalizer;
  for (auto& frame : window_) marginalizer.setPoseBlock(frame->pose.data());
  std::vector<double*> dropped = {oldest.pose.data(), oldest.speed_bias.data()};
  if (usesLearnedBias()) dropped.push_back(oldest.learned_bias.data());
  std::unordered_set<std::uint64_t> marginalized_tracks;
  for (const Residual& residual : residuals) {
    const bool touches = std::any_of(residual.blocks.begin(), residual.blocks.end(), [&](const double* block) {
      return block == oldest.pose.data() || block == oldest.speed_bias.data() || block == oldest.learned_bias.data();
    });
    // The old prior always joins: its information carries over into the new one.
    if (!touches && residual.cost != prior_.get()) continue;
    if (residual.visual) {
      // Only tracks anchored here touch this pose (the anchor is the first window observation),
      // and only those that survived the outlier check.
      if (!with_features || !tracks_.count(residual.track_id)) continue;
      if (marginalized_tracks.insert(residual.track_id).second) dropped.push_back(residual.blocks[2]);
    }
    marginalizer.addResidualBlock(residual.cost, residual.loss, residual.blocks);
  }
  // The marginalized tracks' observations in later frames went into the prior with them.
  bool prior_ok = false;
  try {
    MarginalizationOptions marginalization_options;
    marginalization_options.eigenvalue_epsilon = options_.marginalization_eigenvalue_epsilon;
    LinearPrior prior = marginalizer.marginalize(dropped, marginalization_options);
    if (!prior.blocks.empty() && prior.J.allFinite() && prior.r0.allFinite()) {
      prior_ = std::make_unique<MarginalizationPrior>(std::move(prior));
      prior_ok = true;
    }
  } catch (const std::exception&) {
    prior_ok = false;
  }
  ++stats_.marginalizations;
  if (!prior_ok) {
    // Keep the gauge fixed: a fresh prior on the next frame from the (inflated) initial stds.
    ++stats_.marginalization_fallbacks;
    prior_.reset();
  }
  // Consumed tracks: their observations so far are in the prior; new ones start a new segment.
  for (std::uint64_t id : marginalized_tracks) tracks_.erase(id);
  dropOldestFrame(with_features);
  if (!prior_ok) {
    WindowFrame& first = *window_.front();
    first.bias_prior = true;
    const InitialStdOptions& s = options_.initial_std;
    Eigen::Matrix<double, 15, 1> std_dev;
    std_dev << Eigen::Vector3d::Constant(s.position_m), Eigen::Vector3d::Constant(s.attitude_rad),
        Eigen::Vector3d::Constant(s.velocity_mps), Eigen::Vector3d::Constant(s.gyro_bias_radps),
        Eigen::Vector3d::Constant(s.accel_bias_mps2);
    LinearPrior prior;
    prior.blocks = {first.pose.data(), first.speed_bias.data()};
    prior.ambient_sizes = {kPoseSize, kSpeedBiasSize};
    prior.tangent_sizes = {kPoseTangentSize, kSpeedBiasSize};
    prior.is_pose = {true, false};
    prior.x0 = {Eigen::Map<const Eigen::VectorXd>(first.pose.data(), kPoseSize),
                Eigen::Map<const Eigen::VectorXd>(first.speed_bias.data(), kSpeedBiasSize)};
    prior.J = (options_.failure.reinit_std_inflation * std_dev).cwiseInverse().asDiagonal();
    prior.r0 = Eigen::VectorXd::Zero(15);
    prior_ = std::make_unique<MarginalizationPrior>(std::move(prior));
  }
}

void SlidingWindowEstimator::dropOldestFrame(bool features_marginalized) {
  const WindowFrame& oldest = *window_.front();
  const std::uint64_t oldest_id = oldest.id;
  const std::uint64_t front_id = oldest_id;
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    Track& track = it->second;
    if (track.observations.empty() || track.observations.front().first != oldest_id) {
      ++it;
      continue;
    }
    if (track.has_depth && !features_marginalized && track.observations.size() > 1) {
      // Re-anchor at the next observation, keeping the point (consistent: the old anchor's
      // observation is dropped, not counted twice).
      const Eigen::Vector3d b(track.observations.front().second.x(),
                                                 track.observations.front().second.y(), 1.0);
      const SE3 T_W_Ca = oldest.T_W_B() * options_.T_B_C;
      const Eigen::Vector3d p_W = T_W_Ca * (b / track.inverse_depth);
      const SE3 T_W_Cn = window_[track.observations[1].first - front_id]->T_W_B() * options_.T_B_C;
      const double z = (T_W_Cn.inverse() * p_W).z();
      track.has_depth = z > options_.visual.triangulation.min_depth_m;
      if (track.has_depth) track.inverse_depth = 1.0 / z;
    } else {
      track.has_depth = false;
    }
    track.observations.erase(track.observations.begin());
    if (track.observations.empty()) {
      it = tracks_.erase(it);
    } else {
      ++it;
    }
  }
  window_.pop_front();
}

void SlidingWindowEstimator::recoverFromFailure(const PendingFrame& frame, const std::string& reason,
                                                const std::optional<Eigen::Vector3d>& velocity_W) {
  diagnostics_.failures.push_back({frame.t_cam_ns, reason});
  const TimestampNs t_imu_ns = frame.t_cam_ns + secondsToNs(options_.time_offset_s);
  ImuState state = last_good_ ? *last_good_ : ImuState{};
  if (velocity_W && velocity_W->allFinite()) state.v_W = *velocity_W;
  // Constant-velocity extrapolation: the IMU may be what failed.
  const double dt = std::max(0.0, nsToSeconds(t_imu_ns - state.t_ns));
  if (!state.v_W.allFinite() || state.v_W.norm() > options_.failure.max_speed_mps) state.v_W.setZero();
  state.p_W_B += state.v_W * dt;
  state.t_ns = t_imu_ns;
  PendingFrame restart = frame;
  restart.learned.reset();
  startWindow(state, restart, options_.failure.reinit_std_inflation, false);
  recordPose(frame);
}

std::optional<ImuState> SlidingWindowEstimator::currentState() const {
  if (window_.empty()) return std::nullopt;
  return frameState(*window_.back());
}

EstimatorDiagnostics SlidingWindowEstimator::diagnostics() const {
  EstimatorDiagnostics d = diagnostics_;
  const double solves = std::max<double>(1.0, static_cast<double>(stats_.solves));
  d.counters["mean_solver_iterations"] = static_cast<double>(stats_.iterations) / solves;
  d.counters["mean_features_in_window"] = static_cast<double>(stats_.features) / solves;
  d.counters["learned_factors"] = static_cast<double>(stats_.learned_factors);
  d.counters["imu_gaps_bridged"] = static_cast<double>(stats_.imu_gaps);
  d.counters["imu_samples_dropped"] = static_cast<double>(stats_.imu_dropped);
  d.counters["outlier_tracks"] = static_cast<double>(stats_.outlier_tracks);
  d.counters["marginalizations"] = static_cast<double>(stats_.marginalizations);
  d.counters["marginalization_fallbacks"] = static_cast<double>(stats_.marginalization_fallbacks);
  d.counters["repropagations"] = static_cast<double>(stats_.repropagations);
  d.counters["frames_skipped"] = static_cast<double>(stats_.frames_skipped);
  d.counters["gated_tracks"] = static_cast<double>(stats_.gated_tracks);
  d.counters["gated_frames"] = static_cast<double>(stats_.gated_frames);
  d.counters["gated_imu_windows"] = static_cast<double>(stats_.gated_imu);
  d.counters["gating_resolves"] = static_cast<double>(stats_.resolves);
  d.counters["failures"] = static_cast<double>(diagnostics_.failures.size());
  d.counters["learned_rotation_floored"] = static_cast<double>(stats_.rotation_floored);
  d.counters["learned_rejected"] = static_cast<double>(stats_.learned_rejected);
  if (stats_.biased_factors > 0) {
    d.counters["learned_translation_slow_share"] = stats_.bias_alpha_sum / static_cast<double>(stats_.biased_factors);
  }
  if (stats_.learned_factors > 0) {
    d.counters["learned_rotation_mean_inflation"] =
        std::exp(stats_.rotation_inflation_log / static_cast<double>(stats_.learned_factors));
  }
  d.counters["learned_gyro_measured_rotations"] = static_cast<double>(stats_.gyro_measured_rotations);
  d.counters["window_size"] = static_cast<double>(options_.window_size);
  if (stats_.frontend_calls > 0) d.timings_ms["frontend"] = stats_.frontend_ms / static_cast<double>(stats_.frontend_calls);
  if (stats_.learned_calls > 0) d.timings_ms["learned"] = stats_.learned_ms / static_cast<double>(stats_.learned_calls);
  if (stats_.solves > 0) d.timings_ms["solve"] = stats_.solve_ms / solves;
  if (stats_.marginalizations > 0) {
    d.timings_ms["marginalization"] = stats_.marginalization_ms / static_cast<double>(stats_.marginalizations);
  }
  return d;
}

}  // namespace ssf::optimizer
