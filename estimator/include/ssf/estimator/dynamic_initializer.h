#pragma once
// Dynamic initialization: a platform already moving (a car driving off, a MAV in flight)
// gets its gravity direction, velocity and metric scale from a short window of tracked
// features and the IMU, where the static initializer would wait for a rest that never
// comes.
//
// The linear visual-inertial problem (the closed form of Martinelli, as OpenVINS solves
// it): with the IMU preintegrated from the first frame, the body position at frame k in
// the first body frame B0 is p_k = v0 t_k + g t_k^2 / 2 + alpha_k, and every observation
// of a feature at P (in B0) says that P lies on the ray of its normalized coordinates:
// two equations linear in (v0, g, P). The features are eliminated (Schur complement),
// then v0, and gravity is solved on the sphere |g| = 9.81 (a secular equation); the
// unconstrained |g| tells whether the window's measurements agree. Pixel noise sits in
// that problem's matrix (it biases the solution: 0.66 m/s at 0.5 px over 1 s), so
// Levenberg-Marquardt on the Huber reprojection errors refines it, with the IMU
// kinematics as hard constraints; its RMS is the second agreement test. Last, the
// window's information must pin velocity and gravity to within the initial covariance
// the filter is handed (refused otherwise: too little excitation).
//
// Biases are taken as given (zero before any estimate): over a window of about a second
// EuRoC-size gyro biases turn the camera by ~2 mrad; the filter estimates them afterwards
// from an initial covariance that allows for this start.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ssf/core/feature_frontend.h"
#include "ssf/estimator/imu.h"
#include "ssf/estimator/imu_state.h"
#include "ssf/core/se3.h"

namespace ssf {

struct DynamicInitOptions {
  double window_s = 1.0;             ///< span of the frames the problem uses [s]
  int min_frames = 5;                ///< frames (with observations) in the window [-]
  int min_features = 20;             ///< features seen in at least min_observations frames [-]
  int min_observations = 4;          ///< observations of a feature for it to count [-]
  double min_parallax_deg = 1.25;    ///< mean angle a feature's ray turns first -> last frame: less is
                                     ///< too little parallax for depth (a still platform: static init's
                                     ///< job). An angle, so one bound fits every resolution (10 px at
                                     ///< EuRoC's 458 px focal) [deg]
  double max_gravity_error = 2.0;    ///< | |g of the linear solution| - 9.81 | above which the window disagrees [m/s^2]
  double max_reprojection_rms_px = 2.0;  ///< after refinement, above which the window disagrees [px]
  double pixel_std_px = 1.0;         ///< tracking noise assumed for the start's own uncertainty [px]
  double attitude_std_rad = 0.03;    ///< initial roll/pitch std of the state it returns; a window that
                                     ///< fixes gravity less well is refused [rad]
  double velocity_std_mps = 0.3;     ///< initial velocity std; likewise (a car cruising at constant
                                     ///< speed leaves scale, hence velocity, open) [m/s]
};

/// One frame of the window: time on the IMU clock (t_cam + td) and its observations.
struct DynamicInitFrame {
  TimestampNs t_ns = 0;
  FrameObservations observations;
};

struct DynamicInitResult {
  std::optional<ImuState> state;  ///< at the last frame (IMU clock), world at B0 with yaw 0; when accepted
  std::string reason;             ///< why not, otherwise empty
  double gravity_norm = 0.0;      ///< |g| of the unconstrained linear solution [m/s^2]
  double reprojection_rms_px = 0.0;  ///< after refinement [px]
  double velocity_std_mps = 0.0;  ///< the window's own velocity uncertainty (worst direction) [m/s]
  double attitude_std_rad = 0.0;  ///< and gravity direction's [rad]
  int features = 0;               ///< features in the problem
};

/// `frames` oldest first; `imu` must cover them. T_B_C: camera -> body; focal_px for the
/// image-unit weights; gyro_bias subtracted from the gyroscope.
DynamicInitResult initializeDynamic(const std::vector<ImuSample>& imu, const std::vector<DynamicInitFrame>& frames,
                                    const SE3& T_B_C, double focal_px, const DynamicInitOptions& options,
                                    const Eigen::Vector3d& gyro_bias = Eigen::Vector3d::Zero());

}  // namespace ssf
