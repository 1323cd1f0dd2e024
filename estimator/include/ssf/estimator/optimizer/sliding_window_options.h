#pragma once
// Options of the sliding-window estimator (sliding_window_estimator.h). One struct per
// concern, in-class defaults with units; the YAML form (config/estimators/sliding_window.yaml)
// is parsed and range-checked in one place (sliding_window_config.h). Sensor calibration
// (IMU noise, T_B_C, td, focal length) comes from the dataset, not from this file.
// The measurements behind the defaults: docs/DESIGN.md §8 (window) and §9 (learned).
#include <optional>
#include <string>

#include "ssf/core/field_problem.h"
#include "ssf/estimator/imu.h"
#include "ssf/estimator/optimizer/imu_preintegration.h"
#include "ssf/core/se3.h"
#include "ssf/estimator/dynamic_initializer.h"
#include "ssf/estimator/initialization_mode.h"
#include "ssf/estimator/static_initializer.h"
#include "ssf/estimator/triangulation.h"
#include "ssf/estimator/zero_velocity_detector.h"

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
  /// Wall-time cap per frame [s]; a safety net only: iterations bound the work, so results
  /// do not depend on machine load.
  double max_solver_time_s = 1.0;
  int num_threads = 1;                 ///< Ceres threads [-]
};

/// How a learned RelativePoseMeasurement becomes a weighted residual (DESIGN.md §9).
/// Variance per tangent entry ([rho; phi] order):
///   σ² = max(base · c, min_variance) · s_image · s_imu / w
///   base    = the predicted variance (use_predicted_variance, when the source predicts
///             one), else configured_*_variance
///   c       = translation_correlation_frames on the translation of a pair the IMU measured
///             (complete window, not bridged or gated), else 1
///   s_image = image_missing_variance_scale when the network saw a missing image, else 1
///   s_imu   = imu_missing_variance_scale when it saw a missing IMU window, else 1
///   w       = the fusion gate, in [gate_min_weight, 1]
struct LearnedResidualOptions {
  bool use_predicted_variance = true;
  double configured_translation_variance = 1e-4;  ///< [m^2] per axis, when no variance is predicted
  double configured_rotation_variance = 3e-5;     ///< [rad^2] per axis
  double min_translation_variance = 1e-6;         ///< floor on any translation variance [m^2]
  /// c [-] >= 1: frames over which the network's translation errors stay correlated, so
  /// that a run of them carries the information of one. 1: the translation-bias state
  /// below models the correlation instead.
  double translation_correlation_frames = 1.0;
  /// τ [frames] of the translation-bias state (gauss_markov_factor.h): each frame carries
  /// b_k [m], the slow part of its learned translation's error, b_k = φ b_{k−1} + η with
  /// φ = exp(−1/τ); the learned factor measures t_net − b_k (BiasedRelativePoseFactor).
  /// Of the translation variance σ² (base, floored), the share α is b's stationary
  /// variance and (1 − α) σ² · s_image · s_imu / w the factor's white part; the window's
  /// first b gets N(0, α σ²). 0 disables; needs c = 1. 30: chosen on simulated replays.
  double translation_bias_correlation_frames = 30.0;
  double translation_bias_fraction = 0.9;          ///< α [-] in (0, 1); with the whiteness check, its largest value
  /// Pairs [-] over which α is measured online (learned_translation_whiteness.h): the
  /// differences of consecutive network-vs-IMU translation errors give the white share per
  /// axis, α = min(1 − white share at its upper 2σ bound, translation_bias_fraction), and an
  /// axis with α < 0.05 is white (α = 0). Before min_samples pairs α is its largest value.
  /// 0 disables (α fixed).
  int translation_bias_whiteness_frames = 40;
  int translation_bias_whiteness_min_samples = 5;  ///< [-] >= 1
  /// Cap on b's stationary std per axis [m]; 0: none. A b as wide as the network's claimed
  /// σ would absorb velocity errors the IMU cannot see.
  double translation_bias_max_std_m = 0.03;
  double min_rotation_variance = 1e-8;            ///< floor on any rotation variance [rad^2]
  double image_missing_variance_scale = 100.0;    ///< s_image [-] (>= 1)
  double imu_missing_variance_scale = 4.0;        ///< s_imu [-] (>= 1)
  /// Fusion gate: none -> w = 1; visual -> w = w_min + (1 − w_min) · v^γ, v the share of the
  /// visual feature the fusion mask kept (clamped to [0, 1], NaN counts as 1). A mask that
  /// dropped most of the image says the measurement mostly repeats the IMU's information.
  enum class Gate { kNone, kVisual } gate = Gate::kNone;
  double gate_min_weight = 0.1;                   ///< w_min [-] in (0, 1]
  double gate_exponent = 1.0;                     ///< γ [-] > 0
  RobustLossOptions loss{RobustLossKind::kHuber, 3.0};
  /// Pairs H [-] over which learned rotations are calibrated against the gyroscope
  /// (learned_rotation_consistency.h), from pairs with a complete IMU window: per axis, the
  /// disagreement d = Log(ΔR_imu⁻¹ ΔR_learned) floors the rotation variance at
  ///   σ²_rot >= s² + (H − 1) · drift²,  s² = median(d²)/0.455, drift² = max(0, median(d)² − s²·π/(2n))
  /// so that a drifting network cannot drag the gyro bias. 0 disables.
  int rotation_consistency_frames = 40;
  int rotation_consistency_min_samples = 5;       ///< pairs before the floor applies [-] >= 1
  /// Floor on the learned rotation variance per axis [rad²] where the gyroscope measured the
  /// pair (complete IMU window, not gated); 0 disables. There the gyro is ~100x more precise:
  /// at σ = 0.1 rad the learned rotation keeps < 1e-4 of its information and cannot corrupt
  /// the gyro bias. Other pairs keep the network's variance: there it is the measurement.
  double gyro_measured_rotation_variance = 1e-2;
  /// Confidence [-] of the χ²(6) gross-outlier test of a learned measurement at the IMU
  /// prediction of its frame; a failing one is left out. Test covariance: the weighted
  /// variance plus the preintegration's and (outlier_velocity_std_mps · Δt)² per translation
  /// axis. Not tested when the IMU window was bridged or the network saw none. 0 disables.
  double outlier_confidence = 0.9999;
  double outlier_velocity_std_mps = 0.5;          ///< velocity uncertainty of the prediction [m/s] > 0
  int outlier_max_consecutive = 3;                ///< rejections in a row, then one is taken (the state may be wrong) [-] >= 0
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
  /// solve after gating while at least as many tracks with parallax failed to triangulate
  /// or to project (the state no longer explains the images; tracks without parallax, as
  /// at rest, and still frames do not count) [-].
  int max_starved_frames = 20;
  /// Hybrid divergence: at least `learned_divergence_rejections` of the learned measurements
  /// of the last this many frames failed the outlier test (LearnedResidualOptions::
  /// outlier_confidence): the state, not the network, has left the truth, and the window
  /// re-initializes with the velocity of the newest learned translation. 0 disables [-].
  int learned_divergence_frames = 20;
  int learned_divergence_rejections = 10;   ///< [-] >= 1
  int starvation_min_observed = 20;         ///< features a frame must observe to count as starved [-]
  int starvation_min_tracks = 5;            ///< tracks in the solve below which it is starved [-]
};

struct SlidingWindowOptions {
  SlidingWindowMode mode = SlidingWindowMode::kClassical;
  std::string name;                    ///< Estimator::name(); empty: from the mode (not read from YAML)
  int window_size = 10;                ///< frames in the window (pose + speed-bias each) [-], >= 2

  // Sensors (filled from the dataset's calibration).
  ImuNoise imu_noise;
  SE3 T_B_C;                           ///< camera -> body
  TimestampNs time_offset_ns = 0;      ///< td, t_imu = t_cam + td (fixed) [ns]

  double max_imu_gap_s = 0.03;         ///< a larger hole between IMU samples is a missing IMU window [s]
  /// The unknown motion inside a bridged hole (imu_preintegration.h): the window's rotation /
  /// velocity / position get a covariance growing with the hole's length, the biases keep
  /// their information. Defaults bound an agile platform; slower ones lose only what they lacked.
  ImuHoleModel imu_hole;
  /// Extra share of its information the IMU factor bridging a hole keeps, on top of the
  /// hole model [-] in (0, 1]; 1 = the model alone.
  double imu_gap_information_scale = 1.0;
  /// Share of its information an IMU factor that failed the imu_gate_ratio test keeps [-] in
  /// (0, 1]: a misaligned or shifted window is wrong as a whole, biases included.
  double imu_gated_information_scale = 1e-4;
  /// An IMU factor whose whitened χ² after the first solve exceeds this many times the median
  /// of the window's IMU factors is down-weighted (imu_gated_information_scale) from then
  /// on: a misaligned or shifted IMU window the other factors contradict. 0 disables [-].
  /// Relative, because after a solve each IMU factor keeps only what the others contradict
  /// (median χ² ~1e-3).
  double imu_gate_ratio = 50.0;
  /// ... and only when that χ² also exceeds the χ²(15) quantile at this confidence [-] in
  /// [0, 1); 0 = the ratio alone, which gates ordinary factors against so small a median.
  double imu_gate_confidence = 0.9999;

  SolverOptions solver;
  LearnedResidualOptions learned;
  VisualResidualOptions visual;
  InitialStdOptions initial_std;
  FailureDetectionOptions failure;
  /// Unless initialized from a known state. dynamic needs the KLT tracks (classical and
  /// full modes); the hybrid mode starts static only.
  InitializationMode initialization = InitializationMode::kStatic;
  StaticInitOptions static_init;       ///< static and auto
  DynamicInitOptions dynamic_init;     ///< dynamic and auto
  /// Zero-velocity factors at rest (zero_velocity_detector.h): a still frame gets v = 0 and
  /// "no motion since the previous frame" factors (and, with update_gyro_bias, mean gyro =
  /// b_g), and does not count towards visual starvation. Default: at the start only.
  ZeroVelocityOptions zero_velocity = startOnlyZeroVelocity();

  double marginalization_eigenvalue_epsilon = 1e-8;  ///< relative; see marginalization.h [-]
};

/// The first option out of range: its YAML key (dotted) and what is wrong; nullopt when valid.
std::optional<config::FieldProblem> findOptionsProblem(const SlidingWindowOptions& options);
/// The same for the zero-velocity options (key "zero_velocity.<name>").
std::optional<config::FieldProblem> findZeroVelocityProblem(const ZeroVelocityOptions& options);
/// The same for the dynamic start's options (key "dynamic_init.<name>").
std::optional<config::FieldProblem> findDynamicInitProblem(const DynamicInitOptions& options);

std::string toString(SlidingWindowMode mode);
std::string toString(RobustLossKind kind);
std::string toString(LinearSolverKind kind);
std::string toString(LearnedResidualOptions::Gate gate);

}  // namespace ssf::optimizer
