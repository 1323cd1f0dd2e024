#pragma once
// Options of the sliding-window estimator (sliding_window_estimator.h). One struct per
// concern, in-class defaults with units; the YAML form (config/estimators/sliding_window.yaml)
// is parsed and range-checked in one place (sliding_window_config.h). Sensor calibration
// (IMU noise, T_B_C, td, focal length) comes from the dataset, not from this file.
#include <optional>
#include <string>

#include "ssf/estimator/imu.h"
#include "ssf/estimator/optimizer/imu_preintegration.h"
#include "ssf/estimator/se3.h"
#include "ssf/estimator/static_initializer.h"
#include "ssf/estimator/triangulation.h"

namespace ssf::optimizer {

/// Which residuals join the IMU factors (issue 9: one optimizer, three modes).
enum class SlidingWindowMode {
  kHybrid,     ///< IMU + learned relative poses
  kClassical,  ///< IMU + inverse-depth reprojection of KLT tracks (OKVIS-like)
  kFull,       ///< IMU + learned + reprojection
};

enum class RobustLossKind { kNone, kHuber, kCauchy };

struct RobustLossOptions {
  RobustLossKind kind = RobustLossKind::kHuber;
  double scale = 1.0;   ///< ceres loss parameter a, in whitened units (|r|² = a² is the kink) [-]
};

enum class LinearSolverKind { kDenseSchur, kSparseSchur, kDenseQr, kSparseNormalCholesky };

struct SolverOptions {
  LinearSolverKind linear_solver = LinearSolverKind::kDenseSchur;  ///< sparse_schur uses SuiteSparse
  int max_iterations = 8;              ///< Levenberg-Marquardt iterations per frame [-]
  /// Wall-time budget per frame [s]. A safety cap only: a budget that binds makes results
  /// depend on machine load, and comparisons must be reproducible (iterations bound the work).
  double max_solver_time_s = 1.0;
  int num_threads = 1;                 ///< Ceres threads [-]
};

/// How a learned RelativePoseMeasurement becomes a weighted residual.
/// Effective variance (per tangent entry, [rho; phi] order):
///   σ² = max(base · c, min_variance) · s_image · s_imu / w
///   base    = the measurement's predicted variance when `use_predicted_variance` and the
///             source predicts one, else `configured_variance_*`
///   c       = translation_correlation_frames for the translation entries of a pair the IMU
///             measured (complete window, not bridged or gated), else 1
///   s_image = image_missing_variance_scale when the network saw a missing image, else 1
///   s_imu   = imu_missing_variance_scale when it saw a missing IMU window, else 1
///   w       = fusion gate (below), in [gate_min_weight, 1]
/// Fusion gate (`gate`): `none` -> w = 1; `visual` -> w = w_min + (1 − w_min) · v^γ with
/// v = visual_selection ∈ [0, 1] (the share of the visual feature the fusion mask kept,
/// clamped; NaN counts as 1), γ = gate_exponent. Rationale: the IMU factor already
/// carries the inertial information, so what a learned measurement adds beyond it is
/// what the network took from the image; a mask that dropped most of the image says
/// the measurement is mostly re-used inertial information and is down-weighted
/// instead of being counted twice.
struct LearnedResidualOptions {
  bool use_predicted_variance = true;
  double configured_translation_variance = 1e-4;  ///< [m^2] per axis, when no variance is predicted
  double configured_rotation_variance = 3e-5;     ///< [rad^2] per axis
  double min_translation_variance = 1e-6;         ///< floor on any translation variance [m^2]
  /// c [-] >= 1: a network's translation errors are correlated in time. Its regressor
  /// carries a state over overlapping inputs, so consecutive errors are nearly equal
  /// (measured on replays of the shipped soft / hard networks, simulator worlds 9001-9003
  /// and 9011-9014: lag-1 correlation 0.94-1.00 on the car and MAV, 0.4-0.9 hand-held;
  /// the sum of 40 consecutive errors has 8-37x the variance 40 independent ones would).
  /// Weighted as white noise, a run of such measurements out-votes the IMU on velocity
  /// and accelerometer bias: the velocity follows the network's slowly varying error and
  /// the position with it (MAV: velocity error 5 m/s after 20 s at 1 m/s flight, per-frame
  /// translation error 0.136 m against the network's own 0.069 m). Multiplying the
  /// translation variance by the number of frames over which the errors stay correlated
  /// gives the white variance that carries about the information the correlated run does.
  /// Pairs the IMU did not measure (bridged holes, gated windows) keep c = 1: there the
  /// network is the measurement (with c everywhere the hand-held under `all` lost 3x).
  /// Default 1: the translation-bias state below models the correlation instead. c = 100
  /// (config/estimators/sliding_window_correlated.yaml, with the bias state off) wins 46 of
  /// 48 held-out cells with no Fail where white weighting wins 40 with 6 Fail
  /// (config/experiments/hybrid_heldout.yaml), but it loses the hand-held under `all` 3x and
  /// breaks the unit tests whose simulated network is white (SlidingWindowLearnedRobustness:
  /// 13 m RMSE instead of < 0.6 m): after shifted or missing IMU windows the network's
  /// translation is what re-anchors the velocity, and c weakens it everywhere.
  double translation_correlation_frames = 1.0;
  /// The network's translation error as a window state (colored-noise augmentation,
  /// gauss_markov_factor.h): each frame carries b_k [m, 3], the slowly varying part of its
  /// learned translation's error, b_k = φ b_{k−1} + η with φ = exp(−1/τ), τ this many
  /// frames; the learned factor measures t_net − b_k (BiasedRelativePoseFactor). Of the
  /// translation variance σ² (base, floored; before c and the scales), the share α =
  /// translation_bias_fraction is the stationary variance of b, the rest, (1 − α) σ² · s_image
  /// · s_imu / w, the white part the factor is weighted with. Unlike c, which weakens every
  /// measurement, the slow error is estimated: where the IMU holds the velocity, b takes up
  /// the network's drift; after a shifted or missing IMU window, b is still known from the
  /// frames before, so the network re-anchors the velocity with its white precision. The
  /// window's first b gets a prior N(0, α σ²). 0 disables [frames]; needs c = 1.
  /// Default on (30 frames, largest α 0.9 with the whiteness check below, std cap 3 cm),
  /// chosen on replays of worlds 9001-9003 and 9011-9014: where c = 1 lost the MAV cells and
  /// c = 100 the hand-held under `all`, hybrid-soft / -hard with it beat the networks on
  /// per-frame translation and rotation in all 84 comparisons on the held-out worlds 61-63
  /// and 71-74 (config/experiments/hybrid_bias.yaml), 0 of 245 runs Fail. The check measures
  /// the shipped networks' slow share at 0.9 (car, MAV) and 0.79 (hand-held).
  double translation_bias_correlation_frames = 30.0;
  double translation_bias_fraction = 0.9;          ///< α [-] in (0, 1); with the whiteness check, its largest value
  /// α measured online (learned_translation_whiteness.h): over the last this many pairs with
  /// a complete IMU window, the difference of consecutive network-vs-IMU translation errors
  /// (free of the state's slowly varying velocity error) gives the white share of the
  /// claimed variance per axis, and α = min(1 − white share, translation_bias_fraction), the
  /// share taken at its upper 2σ bound (LearnedTranslationWhiteness::whiteShareUpperBound);
  /// an axis with α < 0.05 is white (α = 0: the state leaves its factor).
  /// Why: a network whose errors are white gets α ≈ 0 and the white weighting it needs (the
  /// fixed α = 0.9 cost 1.8x RMSE on a white simulated network and missed an accelerometer
  /// fault the network exposes); the shipped networks, whose errors are nearly constant
  /// from pair to pair, keep α near its largest value. Before min_samples pairs, α is its
  /// largest value. 0 disables (α fixed) [pairs].
  int translation_bias_whiteness_frames = 40;
  int translation_bias_whiteness_min_samples = 5;  ///< [-] >= 1
  /// Cap on the stationary std of b per axis [m]; 0: none. Why: the networks' claimed
  /// translation σ is wide along the direction of motion (shipped soft network, median σ_x
  /// 0.30 m on the car, 0.09 m hand-held, against per-pair errors of 0.06-0.08 m), and a
  /// b allowed that large absorbs a velocity error the IMU cannot see: without the cap the
  /// hand-held under `all` loses to the networks (worlds 9001-9003: hybrid-soft 0.075 m
  /// against 0.059 m, hybrid-hard 0.105 against 0.087). The cap costs the car, whose errors
  /// are larger than 3 cm: there the excess goes into the tightly weighted white part
  /// (world 61 clean: 0.120 m with the cap, 0.014 m without, 0.033 m with the white
  /// weighting of translation_bias_correlation_frames 0). A per-profile cap, or one
  /// measured online, is the next step.
  double translation_bias_max_std_m = 0.03;
  double min_rotation_variance = 1e-8;            ///< floor on any rotation variance [rad^2]
  double image_missing_variance_scale = 100.0;    ///< s_image [-] (>= 1)
  double imu_missing_variance_scale = 4.0;        ///< s_imu [-] (>= 1)
  enum class Gate { kNone, kVisual } gate = Gate::kNone;
  double gate_min_weight = 0.1;                   ///< w_min [-] in (0, 1]
  double gate_exponent = 1.0;                     ///< γ [-] > 0
  RobustLossOptions loss{RobustLossKind::kHuber, 3.0};
  /// Rotation calibrated against the gyroscope (learned_rotation_consistency.h). Why: the
  /// gyroscope's rotation over a frame pair is ~100x more precise than a network's, so a
  /// learned rotation adds little but gyro-bias information; a network's rotation errors
  /// are correlated in time (a drift), and weighted as white noise with their predicted
  /// variance they out-vote the gyro-bias prior: the bias follows the network's drift, the
  /// attitude tilts, gravity leaks into the velocity and the position diverges
  /// quadratically (measured: hybrid-soft on the simulated MAV, 157 m after 20 s clean,
  /// Fail under `all`). Over the last H = rotation_consistency_frames pairs with a complete
  /// IMU window, per axis, the disagreement d = Log(ΔR_imu⁻¹ ΔR_learned) gives
  ///   σ²_rot >= s² + (H − 1) · drift²,  s² = median(d²)/0.455, drift² = max(0, median(d)² − s²·π/(2n))
  /// (the white variance that carries as much information over H pairs as the correlated
  /// errors do). A consistent, drift-free network keeps its weight. 0 disables [-].
  int rotation_consistency_frames = 40;
  int rotation_consistency_min_samples = 5;       ///< pairs before the floor applies [-] >= 1
  /// Learned rotations of pairs the gyroscope measured (complete IMU window, not gated)
  /// get at least this variance per axis [rad²] (σ = 0.1 rad = 5.7°); 0 disables. Why: there
  /// the gyro's relative rotation is ~100x more precise than the network's, so the learned
  /// rotation adds no rotation information, and what it adds to the gyro bias is corrupted
  /// by its time-correlated errors, which the consistency floor above only partly absorbs:
  /// measured on the simulated car (replays of the shipped soft network), the learned
  /// rotation's drift tilted the attitude, gravity leaked into the velocity and hybrid-soft's
  /// per-frame translation error (0.104 m) ended worse than the network's own (0.083 m);
  /// with this floor 0.034 m. At 100x the networks' per-pair σ² (0.1-0.3°) the learned
  /// rotation keeps < 1e-4 of its information. Pairs the gyro did not measure (bridged
  /// holes, gated windows) keep the network's rotation variance: there it is the measurement.
  double gyro_measured_rotation_variance = 1e-2;
  /// Gross outliers: a measurement whose residual at the IMU prediction of the new frame
  /// (from the previous frame's solved state) fails the χ²(6) test at `outlier_confidence`
  /// is left out of the window. Covariance of the test: the weighted measurement variance
  /// (after the floors and scales above) plus the prediction's, i.e. the preintegration
  /// covariance and (outlier_velocity_std_mps · Δt)² per translation axis for the unknown
  /// velocity error. Not tested when the IMU window was bridged or the network saw none
  /// (the prediction is then the weaker side). After `outlier_max_consecutive` rejections
  /// in a row the next measurement is taken: the state, not the network, may be wrong.
  /// outlier_confidence 0 disables [-].
  double outlier_confidence = 0.9999;
  double outlier_velocity_std_mps = 0.5;          ///< [m/s] > 0
  int outlier_max_consecutive = 3;                ///< [-] >= 0
};

struct VisualResidualOptions {
  double pixel_noise_px = 1.0;        ///< reprojection std [px]
  double focal_length_px = 460.0;     ///< converts pixels to normalized units [px] (from the camera)
  int min_track_length = 3;           ///< observations in the window before a track is triangulated [-]
  int max_features = 120;             ///< tracks in the problem per frame, longest first [-]
  double outlier_threshold_px = 3.0;  ///< a track whose reprojection error exceeds this after a solve is dropped [px]
  bool marginalize_features = true;   ///< tracks anchored in the marginalized frame go into the prior (VINS-Mono)
  /// Gating after a first solve (as the MSCKF gates features), then one re-solve: a track whose
  /// whitened reprojection χ² over its non-anchor views exceeds the `chi2_confidence` quantile
  /// (dof = 2·views − 1, the depth is estimated) is removed; a frame where more than
  /// `frame_outlier_fraction` of its (at least `frame_min_tracks`) observations fail the 2-dof
  /// test loses all its visual observations instead (spatial or temporal misalignment).
  bool chi2_gating = true;
  double chi2_confidence = 0.999;     ///< gate quantile [-] in (0, 1); each track is re-tested at every solve
  double frame_outlier_fraction = 0.5;  ///< [-] in (0, 1]
  int frame_min_tracks = 6;           ///< [-] >= 1
  TriangulationOptions triangulation; ///< initial depth of a track
  RobustLossOptions loss{RobustLossKind::kHuber, 2.0};
};

/// Standard deviations of the prior on the first frame (and after re-initialization).
struct InitialStdOptions {
  double attitude_rad = 0.01;      ///< [rad]
  double position_m = 0.01;        ///< [m]
  double velocity_mps = 0.05;      ///< [m/s]; a static initialization uses its own (still) value below
  double gyro_bias_radps = 0.005;  ///< [rad/s]
  double accel_bias_mps2 = 0.05;   ///< [m/s^2]
  double static_velocity_mps = 0.02;  ///< velocity std after a static initialization [m/s]
};

/// When a solution is declared a failure (then reported and re-initialized).
struct FailureDetectionOptions {
  double max_speed_mps = 50.0;            ///< plausible bound of the platform (set per profile in the YAML) [m/s]
  double max_gyro_bias_radps = 0.5;       ///< [rad/s]
  double max_accel_bias_mps2 = 2.0;       ///< [m/s^2]
  double max_acceleration_mps2 = 100.0;   ///< largest |v_k − v_{k−1}| / Δt between window frames [m/s^2]
  double max_imu_accel_mps2 = 200.0;      ///< larger readings are dropped as implausible [m/s^2]
  double max_imu_gyro_radps = 40.0;       ///< [rad/s]
  double reinit_std_inflation = 10.0;     ///< initial stds are multiplied by this at re-initialization [-]
  double max_position_jump_m = 1.0;       ///< newest solved position vs its IMU prediction from the previous frame [m]
  double max_mean_chi2 = 100.0;           ///< 2·(final cost) / residual dimensions of the solve; ~1 when consistent [-]
  /// Visual-inertial divergence: this many consecutive frames that observed at least
  /// `starvation_min_observed` features but kept fewer than `starvation_min_tracks` in the
  /// solve after gating (the state no longer explains the images) [-].
  int max_starved_frames = 20;
  /// Hybrid divergence: at least `learned_divergence_rejections` of the learned measurements
  /// of the last `learned_divergence_frames` frames failed the outlier test at the IMU
  /// prediction (LearnedResidualOptions::outlier_confidence). One network output far off is
  /// an outlier; most of them in a row say the state, not the network, has left the truth
  /// (measured on replays of the shipped networks: <= 2 rejections per run on a state that
  /// holds, 66 in a run that drifted 10 m). The window re-initializes with the velocity of
  /// the newest learned translation (the last good state's velocity is the diverged one).
  /// 0 disables [-].
  int learned_divergence_frames = 20;
  int learned_divergence_rejections = 10;   ///< [-] >= 1
  int starvation_min_observed = 20;
  int starvation_min_tracks = 5;
};

struct SlidingWindowOptions {
  SlidingWindowMode mode = SlidingWindowMode::kClassical;
  std::string name;                    ///< Estimator::name(); empty: from the mode (not read from YAML)
  int window_size = 10;                ///< frames in the window (pose + speed-bias each) [-], >= 2

  // Sensors (filled from the dataset's calibration).
  ImuNoise imu_noise;
  SE3 T_B_C;                           ///< camera -> body
  double time_offset_s = 0.0;          ///< td, t_imu = t_cam + td (fixed) [s]

  double max_imu_gap_s = 0.03;         ///< a larger hole between IMU samples is a missing IMU window [s]
  /// The unknown motion inside a bridged hole (imu_preintegration.h, ImuHoleModel): the
  /// preintegrated rotation / velocity / position of such a window get a covariance that
  /// grows with the hole's length (τ³ and faster), the bias random walk keeps its normal
  /// information. Defaults bound an agile platform (measured on real EuRoC flights, see
  /// ImuHoleModel); slower platforms only lose information they did not have. Replaces one global scale on the
  /// whole 15-dim information (1e-4), which either let the biases jump in a hole (the MAV
  /// diverged under `all`) or kept too much of a long hole (1e-6 hurt the car).
  ImuHoleModel imu_hole;
  /// Extra share of its information the IMU factor bridging a hole keeps, on top of the
  /// hole model [-] in (0, 1]; 1 = the model alone.
  double imu_gap_information_scale = 1.0;
  /// Share of its information an IMU factor that failed the imu_gate_ratio test keeps [-] in
  /// (0, 1]: a misaligned or shifted window is wrong as a whole, biases included.
  double imu_gated_information_scale = 1e-4;
  /// An IMU factor whose whitened χ² after the first solve exceeds this many times the median
  /// of the window's IMU factors is down-weighted (imu_gated_information_scale) from then
  /// on: a misaligned or shifted IMU window the other factors contradict (issue 9, --degrade
  /// all). 0 disables [-]. Relative, because the factors' χ² after the solve is structurally
  /// small: each new frame's 15-dim state is mostly determined by its own IMU factor, so the
  /// factor keeps only what the other factors contradict (median ~1e-3 on `ssf simulate` data).
  double imu_gate_ratio = 50.0;
  /// ... and only when that χ² also exceeds the χ²(15) quantile at this confidence [-] in
  /// [0, 1); 0 = the ratio alone. Why: relative to a median of ~1e-3 the ratio alone gates
  /// ordinary factors; with the learned factor weighted for its correlated errors
  /// (translation_correlation_frames) it gated 37 consistent IMU windows in a clean 20-s MAV
  /// run, each a hole in the velocity information (velocity error 2.6 m/s at the end).
  double imu_gate_confidence = 0.9999;

  SolverOptions solver;
  LearnedResidualOptions learned;
  VisualResidualOptions visual;
  InitialStdOptions initial_std;
  FailureDetectionOptions failure;
  StaticInitOptions static_init;       ///< used unless initialized from a known state

  double marginalization_eigenvalue_epsilon = 1e-8;  ///< relative; see marginalization.h [-]
};

/// The first option out of range: its YAML key (dotted) and what is wrong; nullopt when valid.
struct OptionProblem {
  std::string key;
  std::string problem;
};
std::optional<OptionProblem> findOptionsProblem(const SlidingWindowOptions& options);

std::string toString(SlidingWindowMode mode);
std::string toString(RobustLossKind kind);
std::string toString(LinearSolverKind kind);
std::string toString(LearnedResidualOptions::Gate gate);

}  // namespace ssf::optimizer
