#pragma once
// The learned front end's output, as every estimator sees it (DESIGN §1, §3, §4, §9).
//
// A RelativePoseSource turns the stream (previous frame, frame, IMU window between
// them) into the body motion T_{B(k-1) B(k)} with a variance and the fusion masks'
// selection rates. It hides how the measurement is made: the libtorch network in
// learned/ implements it, and so could any other regressor. Estimators (neural
// odometry, the hybrid sliding window, msckf-learned) only hold this interface, so
// estimator/ never sees torch.
//
// Streaming contract (mirrors Estimator): feedImu() gets every IMU sample in time
// order; feedFrame() is called after the samples that bracket the frame. The first
// frame yields nothing (there is no pair yet). A missing frame (empty image) or a
// missing IMU window (no samples since the last frame) is handled inside the source
// as degradations/degraded_sequence.h documents (zeros plus a `missing` flag); the
// measurement says which input was missing so the consumer can inflate its weight.
#include <limits>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "ssf/estimator/estimator.h"
#include "ssf/core/se3.h"
#include "ssf/core/time.h"

namespace ssf {

struct RelativePoseMeasurement {
  TimestampNs t_prev_ns = 0;        ///< [ns] camera clock, frame k-1
  TimestampNs t_curr_ns = 0;        ///< [ns] camera clock, frame k
  std::size_t index = 0;            ///< clean-sequence index of frame k
  SE3 T_prev_curr;                  ///< T_{B(k-1) B(k)}: translation in the previous body frame [m]
  /// Variance of the tangent error, SE3 order [rho (translation, m^2); phi (rotation vector, rad^2)].
  Vector6d variance = Vector6d::Constant(1.0);
  bool has_predicted_variance = false;  ///< false: `variance` is a configured constant
  /// Fraction of the visual / inertial feature the fusion mask kept, in [0, 1]
  /// (soft: mean mask value; hard: fraction of ones; direct: 1; vision-only: inertial NaN).
  double visual_selection = 1.0;
  double inertial_selection = std::numeric_limits<double>::quiet_NaN();
  bool image_missing = false;       ///< the network saw zeros instead of frame k (or k-1)
  bool imu_missing = false;         ///< the network saw zeros instead of the IMU window
  double inference_ms = 0.0;        ///< [ms] wall time of this measurement
};

class RelativePoseSource {
 public:
  virtual ~RelativePoseSource() = default;
  virtual std::string name() const = 0;
  virtual void feedImu(const ImuSample& sample) = 0;
  /// nullopt for the first frame after construction or reset().
  virtual std::optional<RelativePoseMeasurement> feedFrame(const FrameInput& frame) = 0;
  /// Forget the previous frame and recurrent state (after an estimator re-initializes).
  virtual void reset() = 0;
};

}  // namespace ssf

namespace ssf {

/// CSV for per-frame learned measurements (`ssf run --measurements`), read by the mask
/// analysis: t_prev_ns,t_curr_ns,index,tx,ty,tz,rx,ry,rz (rotation vector, rad),
/// var_tx,var_ty,var_tz,var_rx,var_ry,var_rz,visual_selection,inertial_selection,
/// image_missing,imu_missing,inference_ms. NaN is written as "nan".
std::string relativePoseCsvHeader();
std::string toCsvRow(const RelativePoseMeasurement& m);

}  // namespace ssf
