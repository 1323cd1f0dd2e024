#pragma once
// Options of the MSCKF (Mourikis & Roumeliotis 2007, as OpenVINS implements it).
// One struct, in-class defaults; YAML parsing and range checks live in one place
// outside the filter.
#include "ssf/estimator/imu.h"
#include "ssf/core/se3.h"
#include "ssf/estimator/triangulation.h"
#include "ssf/estimator/zero_velocity_detector.h"

namespace ssf {

/// Standard deviations of the initial error state (diagonal covariance).
struct MsckfInitialStd {
  double attitude_rad = 0.01;        ///< roll/pitch error [rad]
  double yaw_rad = 0.01;             ///< heading error [rad]
  double position_m = 0.01;          ///< [m]
  double velocity_mps = 0.05;        ///< [m/s]
  double gyro_bias_radps = 0.005;    ///< [rad/s]
  double accel_bias_mps2 = 0.05;     ///< [m/s^2]
  double extrinsic_rotation_rad = 0.01;  ///< R_B_C error, when estimated [rad]
  double extrinsic_position_m = 0.01;    ///< p_B_C error, when estimated [m]
  double time_offset_s = 0.005;          ///< td error, when estimated [s]
};

/// When the filter is declared diverged (checked after propagation and after each update).
struct MsckfDivergenceOptions {
  double max_position_std_m = 100.0;       ///< largest allowed position std [m]
  double max_velocity_std_mps = 10.0;      ///< largest allowed velocity std [m/s]
  double max_attitude_std_rad = 1.0;       ///< largest allowed attitude std [rad]
  double max_speed_mps = 100.0;            ///< largest plausible speed [m/s]
  double max_accel_bias_mps2 = 2.0;        ///< largest plausible accelerometer bias [m/s^2]
  double max_gyro_bias_radps = 0.5;        ///< largest plausible gyroscope bias [rad/s]
  double max_rejected_share = 0.5;         ///< a frame whose gate rejects more than this share of features is suspect [-]
  int min_gated_features = 10;             ///< ... when at least this many features were gated [-]
  int max_suspect_frames = 3;              ///< consecutive suspect frames declared a divergence [-]
  double reinit_covariance_inflation = 10.0;  ///< initial variances are multiplied by this at re-initialization [-]
};

/// Slow-drift detection from the visual updates' innovations over a sliding window
/// (msckf_consistency_monitor.h): fires when the window's pooled NIS or the gate's
/// rejected share is implausible for a consistent filter; the filter then reports a
/// failure and re-initializes like any other divergence. Defaults measured on the
/// rendered 60 s runs (mav/car/handheld, tools/msckf_figures.sh): the largest clean
/// 5 s window has NIS/dof 0.036-0.055 and 1.5-1.9x the run's median; drifting runs
/// of the `all` preset (car seeds 1, 2; handheld 1-3) reach 5-8x.
struct MsckfConsistencyOptions {
  bool enabled = true;              ///< run the checks
  double window_s = 5.0;            ///< frames pooled over this much camera time [s]
  int min_dof = 50;                 ///< a NIS test needs this many pooled degrees of freedom [-]
  double nis_false_alarm = 1e-6;    ///< absolute test: NIS above the chi-square(dof) quantile 1 - this fires [-]
  /// Relative test: a window whose NIS/dof exceeds this times the median NIS/dof of the
  /// windows since (re)initialization fires (0: off). Needed because pixel_noise_px is
  /// conservative (0.7 px against the ~0.09 px the KLT front end delivers on rendered
  /// data), so a healthy window's NIS/dof is ~0.02-0.06, far below the absolute test. [-]
  double max_nis_ratio = 4.0;
  int min_reference_frames = 100;   ///< the relative test needs this many earlier windows [-]
  /// Rejected / gated features over the window above this fires (1: off). A consistent
  /// filter's gate rejects 1 - chi2_confidence (5 %) plus the front end's outliers;
  /// clean rendered runs: at most 1.2 %. [-]
  double max_rejected_share = 0.5;
  int min_gated = 50;               ///< the rejection test needs this many gated features in the window [-]
  /// Added to the velocity std of the state re-initialized after a slow drift [m/s]: its
  /// velocity error is not bounded by the covariance it drifted with (car, `all` seed 2:
  /// 2 m/s error against a 0.1 m/s std at detection). Measured there: 1 m/s gives t_rel
  /// 11.8 % where the plain re-initialization gives 31.4 % (no detection: 23.7 %).
  double reinit_velocity_std_mps = 1.0;
};

/// The learned relative-pose update between consecutive clones (msckf_relative_pose_update.h).
struct MsckfRelativePoseOptions {
  double variance_scale = 1.0;                ///< multiplies the measurement's variance [-]
  double missing_input_variance_scale = 100.0;///< further factor when the network saw a missing image or IMU window [-]
  bool chi2_gating = true;                    ///< reject measurements failing the 6-dof chi-square test
  double chi2_multiplier = 1.0;               ///< scales the gate threshold [-]
};

struct MsckfOptions {
  ImuNoise imu_noise;                  ///< continuous-time IMU noise densities
  SE3 T_B_C;                           ///< camera -> body extrinsic (initial value when estimated)
  TimestampNs time_offset_ns = 0;      ///< td, t_imu = t_cam + td (initial value when estimated) [ns]

  int max_clones = 11;                 ///< sliding-window size (cloned poses) [-]
  int max_features_per_update = 60;    ///< features used per update, longest tracks first [-]
  int min_track_length = 3;            ///< observations a track needs to be used [-]
  /// Feature measurement std [px]. 0.7 with the KLT front end's affine anchor refinement
  /// (its track error against ground truth at 256x128: median 0.10 px at 10 frames of age,
  /// p90 0.36 px); measured (60 s 256x128 seed 1, ground-truth start, t_rel posyaw):
  /// MAV 0.77 -> 0.71 %, car 1.13 -> 0.95 % against 1.0 px. Deliberately conservative:
  /// the KLT error that survives triangulation with the true poses is 0.090 px RMS on
  /// rendered MAV data (bench/msckf_rendered_bench.cpp), so the rendered Monte-Carlo
  /// NEES is pessimistic (4.18, band [4.58, 7.61]); the measured 0.09 px gives 7.90 and
  /// worse drift (car 0.95 -> 3.47 %), the errors being heavy-tailed and track-correlated.
  double pixel_noise_px = 0.7;
  double focal_length_px = 460.0;      ///< converts pixel noise to normalized coordinates [px]
  bool chi2_gating = true;             ///< reject features whose projected residual fails the chi-square test
  double chi2_confidence = 0.95;       ///< gate quantile [-]
  double chi2_multiplier = 1.0;        ///< scales the gate threshold (OpenVINS's chi2_multipler) [-]
  TriangulationOptions triangulation;  ///< multi-view triangulation limits

  bool first_estimate_jacobians = true;  ///< FEJ: measurement Jacobians at each clone's first estimate, IMU transition at the interval start's
  bool estimate_extrinsic = false;       ///< online camera-IMU extrinsic calibration (6 states)
  bool estimate_time_offset = false;     ///< online camera-IMU time-offset calibration (1 state)

  MsckfInitialStd initial_std;           ///< initial covariance (static initialization)
  /// Initial covariance when started from a known state (--init ground-truth, benchmarking).
  /// Its error is ~0, so initial_std (0.57 deg attitude, 0.29 deg/s gyro bias) let weak,
  /// track-correlated KLT measurements steer attitude and gyro bias. Measured (ssf run
  /// --init ground-truth, 60 s 256x128 seed 1, FEJ on, t_rel posyaw): MAV 2.16 -> 1.81 %,
  /// car 23.3 -> 2.34 % (r_rel 19.3 -> 0.31 deg/100m), handheld 4.88 -> 2.76 %.
  /// Only the IMU-state entries are used; the calibration priors come from initial_std.
  MsckfInitialStd known_state_initial_std{0.001, 0.001, 0.001, 0.01, 0.0002, 0.05, 0.01, 0.01, 0.005};
  MsckfDivergenceOptions divergence;     ///< divergence detection and recovery
  MsckfConsistencyOptions consistency;   ///< slow-drift detection (innovation consistency)
  MsckfRelativePoseOptions relative_pose;  ///< used only when relative-pose measurements are fed (msckf-learned)
  /// Zero-velocity updates at rest (zero_velocity_detector.h): a still frame gets
  /// v_W = 0 (and a gyro-bias measurement) instead of a clone and a visual update.
  /// Default: at the start only (startOnlyZeroVelocity).
  ZeroVelocityOptions zero_velocity = startOnlyZeroVelocity();

  double normalizedNoise() const { return pixel_noise_px / focal_length_px; }  ///< [normalized units]
};

}  // namespace ssf
