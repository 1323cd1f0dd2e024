#pragma once
// The sliding-window estimator (issue 9): a Ceres problem over the last N frames, each
// with a pose block and a speed-bias block (pose_manifold.h), solved once per frame.
//
// Residuals, by mode (SlidingWindowMode):
//  - IMU preintegration factors between consecutive frames (imu_factor.h), always;
//  - learned relative poses T_{B(k-1) B(k)} from a RelativePoseSource (relative_pose_factor.h,
//    weighted as LearnedResidualOptions documents), in hybrid and full modes; optionally
//    with a third block per frame, the network's slow translation error, linked between
//    frames by a Gauss-Markov factor (gauss_markov_factor.h) and marginalized with its frame;
//  - inverse-depth reprojection of KLT tracks (reprojection_factor.h), anchored in the
//    first window frame that saw the track, in classical and full modes;
//  - the marginalization prior (marginalization.h): when the window exceeds N frames the
//    oldest frame's blocks (and, with visual.marginalize_features, the inverse depths of
//    the tracks anchored there) are eliminated by Schur complement; before the first
//    marginalization a prior from the initial standard deviations on the first frame
//    fixes the gauge (position and yaw).
// Initialization: from a known state (initializeFromState, flagged in diagnostics) or a
// static window (static_initializer.h: gravity alignment of roll/pitch, gyro bias, yaw 0).
// Robustness:
//  - a missing frame adds a frame with only its IMU factor (and a learned factor, if
//    any, inflated by image_missing_variance_scale) and still records a pose;
//  - a hole in the IMU stream longer than max_imu_gap_s is bridged by interpolated
//    readings, its IMU factor's motion part getting the covariance of the unknown motion
//    in the hole (imu_hole, growing with the hole's length; biases keep theirs); the
//    learned factor of that interval is inflated by imu_missing_variance_scale when the
//    network saw the missing window; non-finite, out-of-order or implausible samples are dropped;
//  - learned rotations are calibrated against the gyroscope (LearnedResidualOptions::
//    rotation_consistency_frames): their variance is at least what their disagreement
//    with the preintegrated rotation shows, a drift counted as correlated; where the gyro
//    measured the pair they are floored further (gyro_measured_rotation_variance);
//  - a learned measurement that fails a chi-square test at the IMU prediction of its frame
//    (LearnedResidualOptions::outlier_confidence) is left out;
//  - visual gating after a first solve (VisualResidualOptions::chi2_gating): tracks failing
//    the chi-square test are removed, frames most of whose observations fail lose their
//    visual factors, IMU factors far above the window median (imu_gate_ratio) and above the
//    χ²(15) quantile (imu_gate_confidence) are down-weighted like a bridged hole, and the window is solved again; in hybrid mode the IMU gating alone (the
//    learned poses expose a misaligned, shifted or biased IMU window);
//  - a health check after each solve (FailureDetectionOptions): solver failure, non-finite
//    state, implausible speed / bias / acceleration, the newest position jumping away from
//    its IMU prediction, an exploding mean chi-square, or a run of frames whose features the
//    state no longer explains (visual starvation) is reported as a FailureEvent (time,
//    reason) and the window re-initializes from the last good state (constant-velocity
//    extrapolation to the frame, initial stds inflated); for a starvation run, the last
//    state before the run began.
// Time offset td is fixed (t_imu = t_cam + td); a frame waits until the IMU reaches its
// IMU time. Trajectory poses carry camera timestamps. Not thread-safe.
#include <array>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "ssf/estimator/estimator.h"
#include "ssf/core/feature_frontend.h"
#include "ssf/estimator/optimizer/sliding_window_options.h"
#include "ssf/estimator/relative_pose_measurement.h"

namespace ceres {
class CostFunction;
class LossFunction;
}  // namespace ceres

namespace ssf::optimizer {

class ImuPreintegration;
class ImuFactor;
class LearnedRotationConsistency;
class LearnedTranslationWhiteness;
class MarginalizationPrior;
class PoseManifold;
class ProblemBuilder;
class TrackReprojection;
// The window's private parts (estimator/src/optimizer/sliding_window_*.h).
struct WindowFrame;
struct WindowResidual;
struct WindowResiduals;
struct WindowTrack;

class SlidingWindowEstimator final : public Estimator {
 public:
  /// `learned` is needed by hybrid/full modes, `frontend` by classical/full; either may be
  /// null (hybrid without a source runs on the IMU alone). Throws std::invalid_argument
  /// for options out of range.
  SlidingWindowEstimator(SlidingWindowOptions options, std::shared_ptr<RelativePoseSource> learned = nullptr,
                         FeatureFrontend frontend = nullptr);
  ~SlidingWindowEstimator() override;

  std::string name() const override;
  void feedImu(const ImuSample& sample) override;
  void feedFrame(const FrameInput& frame) override;
  void initializeFromState(const ImuState& state) override;
  std::optional<ImuState> currentState() const override;
  const Trajectory& trajectory() const override { return trajectory_; }
  EstimatorDiagnostics diagnostics() const override;

  const SlidingWindowOptions& options() const { return options_; }
  std::size_t windowFrames() const { return window_.size(); }
  /// Learned measurements received (also before initialization), for `ssf run --measurements`.
  const std::vector<RelativePoseMeasurement>& learnedMeasurements() const { return learned_log_; }

 private:
  struct PendingFrame {
    TimestampNs t_cam_ns = 0;
    std::size_t index = 0;
    bool image_missing = false;
    FrameObservations observations;
    std::optional<RelativePoseMeasurement> learned;
  };
  struct SolveResult {
    double final_cost = 0.0;
    int residual_dims = 0;
    std::size_t features = 0;   ///< tracks in the problem
    /// Candidate tracks left out because their rays are near parallel (no parallax yet):
    /// not evidence against the state, unlike tracks that fail to triangulate otherwise.
    std::size_t low_parallax = 0;
    /// Candidates with parallax that the state cannot explain (failed triangulation or views).
    std::size_t unexplained = 0;
  };

  // Frame flow and window start (sliding_window_estimator.cpp).
  bool usesLearned() const;
  bool usesVisual() const;
  void processPending();
  void processFrame(const PendingFrame& frame);
  void startFromInitialState(const PendingFrame& frame, TimestampNs t_imu_ns);
  /// A window frame for `frame` at IMU time t_imu_ns, with the next id.
  std::unique_ptr<WindowFrame> newFrame(const PendingFrame& frame, TimestampNs t_imu_ns);
  /// Solves the window with the newest frame in it, then accepts it or recovers.
  void optimizeWindow(const PendingFrame& frame);
  /// `start_std`: the gauge prior's std when not options.initial_std (a dynamic start's).
  void startWindow(const ImuState& state, const PendingFrame& frame, double std_inflation, bool static_start,
                   const InitialStdOptions* start_std = nullptr);
  /// The gauge prior on `first` (makeGaugePrior), with its learned-bias prior.
  void fixGauge(WindowFrame& first, double std_inflation, bool static_start, const InitialStdOptions* start_std = nullptr);

  // Starting without a known state (sliding_window_start.cpp).
  /// Buffers the frame's tracks and tries the configured start; true once init_state_ is set.
  bool tryToStart(const PendingFrame& frame);
  bool tryStaticStart();
  bool tryDynamicStart();
  double startWindowS() const;
  void recordPose(const PendingFrame& frame);

  // IMU buffer and prediction (sliding_window_prediction.cpp).
  bool imuCovers(TimestampNs t_imu_ns) const;
  void trimImuBuffer();
  /// Preintegrates prev -> next, marks an IMU hole and predicts next's state; the failure
  /// when the buffer cannot cover the interval.
  std::optional<std::string> predict(const WindowFrame& prev, WindowFrame& next);

  // The learned measurement: weighting, bias state and gate (sliding_window_learned_gate.cpp).
  /// The learned translation-bias state is on (hybrid / full with translation_bias_correlation_frames > 0).
  bool usesLearnedBias() const;
  /// The stationary std of a frame's learned translation bias (its network σ, else the configured one).
  Eigen::Vector3d biasStd(const WindowFrame& frame) const;
  /// The stationary std of b for a measurement at slow share α (learnedTranslationBiasStd).
  Eigen::Vector3d stationaryBiasStd(const RelativePoseMeasurement& measurement, const Eigen::Vector3d& alpha) const;
  /// α per axis for a new frame: from the whiteness check when it has enough pairs, else
  /// translation_bias_fraction.
  Eigen::Vector3d learnedBiasAlpha() const;
  /// The measurement belongs to the pair (prev, this frame) and is finite.
  static bool learnedMeasuresPair(const std::optional<RelativePoseMeasurement>& learned, const WindowFrame& prev);
  /// Carries b from prev to next (φ b) with its std and α; feeds the whiteness check.
  void propagateLearnedBias(WindowFrame& prev, WindowFrame& next, const std::optional<RelativePoseMeasurement>& learned,
                            bool learned_valid);
  /// Feeds the whiteness check with the network-vs-IMU translation error of a usable pair.
  void recordTranslationError(const WindowFrame& prev, const WindowFrame& next, const RelativePoseMeasurement* usable);
  /// Gives next its learned measurement: rotation floor from the gyro check, then the outlier gate.
  void attachLearned(const WindowFrame& prev, WindowFrame& next, const RelativePoseMeasurement& measurement);
  void gateLearnedOutlier(const WindowFrame& prev, WindowFrame& next);
  /// Most recent learned measurements failed the outlier test: the reason, else nullopt.
  std::optional<std::string> learnedDivergence();
  /// Restarts after a learned divergence with the velocity of the newest learned translation.
  void recoverFromDivergence(const PendingFrame& frame, const WindowFrame& prev, const std::string& reason);
  /// The variance a window frame's learned factor is whitened with (weighting + rotation floor).
  Vector6d learnedVariance(const WindowFrame& frame) const;
  /// Counts how the gyro check and floor changed a learned factor's rotation variance.
  void recordRotationWeighting(const WindowFrame& frame, const Vector6d& variance);
  /// The pair's IMU window is complete and trusted: gyro_measured_rotation_variance applies.
  bool gyroMeasured(const WindowFrame& frame) const;
  /// The IMU measured the frame pair: neither a bridged hole nor a gated window.
  static bool imuMeasured(const WindowFrame& frame);
  /// Whether `frame`'s learned measurement passes the outlier test at its IMU prediction from `prev`.
  bool learnedConsistentWithImu(const WindowFrame& prev, const WindowFrame& frame) const;

  // Problem build and solve (sliding_window_problem.cpp).
  /// Builds the problem over the window and solves it; throws on a solver failure.
  SolveResult solve(WindowResiduals& residuals);
  void addStateBlocks(ProblemBuilder& builder);
  /// The gauge / marginalization prior and the first frame's learned-bias prior.
  void addPriors(ProblemBuilder& builder);
  /// IMU, learned and bias-link factors between two consecutive window frames.
  void addPairFactors(ProblemBuilder& builder, WindowFrame& prev, WindowFrame& frame);
  void addLearnedFactor(ProblemBuilder& builder, WindowFrame& prev, WindowFrame& frame);

  // Zero-velocity factors (sliding_window_zero_velocity.cpp).
  /// Whether the platform was still from prev to next (the detector's two votes); a still
  /// `next` keeps its mean gyro reading for the bias factor.
  bool stillSince(const WindowFrame& prev, WindowFrame& next, const FrameObservations& observations);
  /// v = 0 on `frame`, no motion from prev to it, and (update_gyro_bias) mean gyro = b_g.
  void addZeroVelocityFactors(ProblemBuilder& builder, WindowFrame& prev, WindowFrame& frame);

  // Visual tracks (sliding_window_tracks.cpp).
  void addObservations(const WindowFrame& frame, const FrameObservations& observations);
  TrackReprojection trackReprojection() const;
  TriangulationStatus triangulateTrack(WindowTrack& track);
  /// Tracks long enough for the problem, longest first.
  std::vector<std::uint64_t> trackCandidates() const;
  struct VisualFactorsAdded {
    std::size_t tracks = 0;
    std::size_t low_parallax = 0;   ///< candidates whose triangulation was ill-conditioned
    std::size_t unexplained = 0;    ///< candidates with parallax that failed to triangulate or to project
  };
  /// Adds the candidates' reprojection factors up to the budget.
  VisualFactorsAdded addVisualFactors(ProblemBuilder& builder);
  void rejectOutlierTracks();

  // Gating after a first solve (sliding_window_gating.cpp).
  /// Solves, gates and re-solves once when gating removed anything; the health failure, if any.
  std::optional<std::string> solveGated(std::size_t observed_features, WindowResiduals& residuals);
  bool gateAfterSolve(const SolveResult& result);
  /// Chi-square gating of tracks and frames after a solve; returns whether anything was removed.
  bool gateVisual();
  /// Down-weights IMU factors far above the window median χ² (imu_gate_ratio); whether any was.
  bool gateImu();

  // Health and recovery (sliding_window_health.cpp).
  std::optional<std::string> checkState() const;
  std::optional<std::string> checkSolve(const SolveResult& result, std::size_t observed_features);
  /// A run of frames whose features the state does not explain: the reason, else nullopt.
  std::optional<std::string> visualStarvation(const SolveResult& result, std::size_t observed_features);
  /// Reports `reason` and restarts the window at the last good state (its velocity replaced
  /// by velocity_W when given), extrapolated to `frame`.
  void recoverFromFailure(const PendingFrame& frame, const std::string& reason,
                          const std::optional<Eigen::Vector3d>& velocity_W = std::nullopt);

  // Marginalization (sliding_window_marginalization.cpp).
  void marginalizeOldest(const std::vector<WindowResidual>& residuals);
  /// The prior left by eliminating the oldest frame's blocks (and, with_features, the tracks
  /// anchored there, returned in marginalized_tracks); null when that failed.
  std::unique_ptr<MarginalizationPrior> marginalizedPrior(const std::vector<WindowResidual>& residuals,
                                                          bool with_features,
                                                          std::unordered_set<std::uint64_t>& marginalized_tracks);
  void dropOldestFrame(bool features_marginalized);
  /// Moves a track's anchor from `oldest` to its next observation, keeping the point.
  void reanchorTrack(WindowTrack& track, const WindowFrame& oldest) const;

  SlidingWindowOptions options_;
  double imu_gate_chi2_ = 0.0;   ///< χ²(15) quantile at options_.imu_gate_confidence (0: none)
  std::shared_ptr<RelativePoseSource> learned_;
  FeatureFrontend frontend_;
  std::unique_ptr<PoseManifold> pose_manifold_;
  std::unique_ptr<ceres::LossFunction> learned_loss_, visual_loss_;

  std::vector<ImuSample> imu_;                  ///< buffered samples (trimmed)
  std::optional<ImuState> init_state_;          ///< known or static start, until the first frame is processed
  bool initialized_from_static_ = false;
  bool initialized_dynamically_ = false;
  std::deque<DynamicInitFrame> start_frames_;   ///< tracks of the start window (IMU clock) until the start
  std::deque<PendingFrame> pending_;
  std::deque<std::unique_ptr<WindowFrame>> window_;   ///< stable block addresses
  std::uint64_t next_frame_id_ = 1;
  std::unordered_map<std::uint64_t, WindowTrack> tracks_;
  std::unordered_set<std::uint64_t> outlier_ids_;
  std::unique_ptr<MarginalizationPrior> prior_;
  std::optional<ImuState> last_good_;
  std::optional<ImuState> good_before_starvation_;  ///< last_good_ when the current starvation run began
  int starved_frames_ = 0;                           ///< current run of visually starved frames
  ZeroVelocityDetector zero_velocity_;
  std::vector<RelativePoseMeasurement> learned_log_;
  std::unique_ptr<LearnedRotationConsistency> rotation_consistency_;   ///< null when disabled
  std::unique_ptr<LearnedTranslationWhiteness> translation_whiteness_;   ///< null when disabled
  struct PairTranslationError {
    std::uint64_t frame_id = 0;   ///< the pair's later frame
    Eigen::Vector3d error;        ///< t_net − t_imu [m]
    Eigen::Vector3d variance;     ///< the network's base translation variance [m²]
  };
  std::optional<PairTranslationError> last_translation_error_;   ///< of the previous pair, if it was usable
  int consecutive_learned_rejections_ = 0;
  std::deque<bool> recent_learned_failures_;   ///< outlier-test outcomes of recent frames (true = failed)

  Trajectory trajectory_;
  EstimatorDiagnostics diagnostics_;
  struct Stats {
    std::size_t solves = 0, iterations = 0, features = 0, learned_factors = 0, imu_gaps = 0;
    std::size_t imu_dropped = 0, outlier_tracks = 0, marginalizations = 0, marginalization_fallbacks = 0;
    std::size_t repropagations = 0, frames_skipped = 0, zero_velocity_frames = 0;
    std::size_t gated_tracks = 0, gated_frames = 0, gated_imu = 0, resolves = 0;
    std::size_t rotation_floored = 0;      ///< learned factors whose rotation variance the gyro check raised
    std::size_t learned_rejected = 0;      ///< learned measurements left out as gross outliers
    double rotation_inflation_log = 0.0;   ///< Σ log(σ²_used / σ²_predicted), mean over axes
    std::size_t gyro_measured_rotations = 0;   ///< learned factors whose rotation the gyro floor weakened
    std::size_t biased_factors = 0;            ///< learned factors with the translation-bias state
    double bias_alpha_sum = 0.0;               ///< Σ of their α (mean over axes)

    double frontend_ms = 0.0, learned_ms = 0.0, solve_ms = 0.0, marginalization_ms = 0.0;
    std::size_t frontend_calls = 0, learned_calls = 0;
  } stats_;
};

}  // namespace ssf::optimizer
