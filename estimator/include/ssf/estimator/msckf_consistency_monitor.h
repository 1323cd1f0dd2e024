#pragma once
// Slow-drift detection for the MSCKF from its own innovations. A filter that drifts
// away from the truth without any covariance blow-up (e.g. after a corrupted IMU window
// or a camera-IMU misalignment) still shows it in its visual updates: the features'
// normalized innovation squared (NIS) r^T S^-1 r grows and the chi-square gate rejects
// more of them. Three tests over a sliding window of frames:
//
//  - absolute NIS: for a consistent filter the pooled NIS of the window's used
//    features, N = sum NIS_i over D = sum dof_i, is chi-square(D) (a bit less: the gate
//    cuts the tail); inconsistent when N > chi2_quantile(1 - nis_false_alarm, D).
//  - relative NIS: a filter whose feature noise is deliberately conservative (the
//    default pixel noise is ~8x the KLT front end's measured error on rendered data)
//    has N/D << 1 when healthy, so the absolute test only sees gross failures. The
//    window's N/D is compared with the median N/D of the earlier windows since
//    (re)initialization (the last 4096 at least), the scale the front end really delivers: inconsistent when
//    N/D > max_nis_ratio * median.
//  - gate rejections: a consistent filter's gate rejects 1 - confidence of the
//    features plus the front end's outliers; inconsistent when the window's rejected
//    share exceeds max_rejected_share.
//
// Frames without gated features add nothing. The window restarts after a failure.
// Not thread-safe.
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "ssf/estimator/msckf_options.h"
#include "ssf/core/time.h"

namespace ssf {

/// One frame's visual update, as the monitor sees it.
struct MsckfUpdateStatistics {
  double nis_used = 0.0;  ///< sum of the used features' NIS [-]
  int nis_dof = 0;        ///< their degrees of freedom [-]
  int used = 0;           ///< features that passed the gate [-]
  int rejected = 0;       ///< features the gate rejected [-]
};

/// The window's pooled statistics.
struct MsckfConsistencyWindow {
  double nis = 0.0;         ///< pooled NIS of used features [-]
  double dof = 0.0;         ///< their degrees of freedom [-]
  int used = 0, rejected = 0;
  double span_s = 0.0;      ///< camera time from the window's first frame to its last [s]
  double nisPerDof() const { return dof > 0.0 ? nis / dof : 0.0; }
  double rejectedShare() const { return used + rejected > 0 ? static_cast<double>(rejected) / (used + rejected) : 0.0; }
};

class MsckfConsistencyMonitor {
 public:
  explicit MsckfConsistencyMonitor(MsckfConsistencyOptions options = {});

  /// Adds frame t_cam_ns; returns why the window is inconsistent, or nullopt (also
  /// while disabled or while the window is not yet full).
  std::optional<std::string> add(TimestampNs t_cam_ns, const MsckfUpdateStatistics& frame);
  void reset() {
    frames_.clear();
    reference_.clear();
  }
  MsckfConsistencyWindow window() const;

 private:
  struct Frame {
    TimestampNs t_ns;
    MsckfUpdateStatistics stats;
  };
  MsckfConsistencyOptions options_;
  std::deque<Frame> frames_;
  std::vector<double> reference_;  ///< NIS/dof of every earlier full window since reset
};

}  // namespace ssf
