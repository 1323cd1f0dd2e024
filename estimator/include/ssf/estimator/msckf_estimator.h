#pragma once
// The MSCKF as an Estimator (estimator.h): a feature front end given as a function
// (image -> observations, e.g. the KLT tracker of frontends/, which estimator/ must
// not depend on) feeding MsckfFilter. Unless initialized from a known state it starts
// itself (`initialization`): static — the IMU window must be still
// (static_initializer.h) and so must the features over the same window (a MAV in
// smooth flight or a cruising car passes the IMU test alone); dynamic — gravity,
// velocity and scale from a window of tracks and the IMU while moving
// (dynamic_initializer.h); auto — static when at rest, else dynamic. A frame waits (observations kept) until the IMU reaches its IMU
// time t_cam + td, so a positive time offset larger than the IMU period works with
// the runner's bracketing; its pose enters the trajectory then.
// With a RelativePoseSource (msckf-learned) every frame also goes to the source, and
// its measurement T_{B(k-1) B(k)} updates the filter between the two frames' clones
// right after frame k's visual update. Not thread-safe.
#include <chrono>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "ssf/estimator/estimator.h"
#include "ssf/core/feature_frontend.h"
#include "ssf/estimator/msckf_filter.h"
#include "ssf/estimator/relative_pose_measurement.h"
#include "ssf/estimator/dynamic_initializer.h"
#include "ssf/estimator/initialization_mode.h"
#include "ssf/estimator/static_initializer.h"

namespace ssf {

struct MsckfEstimatorOptions {
  MsckfOptions filter;              ///< the filter
  InitializationMode initialization = InitializationMode::kStatic;  ///< unless initialized from a known state
  StaticInitOptions static_init;    ///< static and auto
  DynamicInitOptions dynamic_init;  ///< dynamic and auto
};

class MsckfEstimator final : public Estimator {
 public:
  /// `relative_poses` may be null (the plain MSCKF).
  MsckfEstimator(MsckfEstimatorOptions options, FeatureFrontend frontend,
                 std::shared_ptr<RelativePoseSource> relative_poses = nullptr);

  std::string name() const override { return relative_poses_ ? "msckf-learned" : "msckf"; }
  void feedImu(const ImuSample& sample) override;
  void feedFrame(const FrameInput& frame) override;
  void initializeFromState(const ImuState& state) override;
  std::optional<ImuState> currentState() const override;
  const Trajectory& trajectory() const override { return trajectory_; }
  EstimatorDiagnostics diagnostics() const override;

  const MsckfFilter& filter() const { return filter_; }

 private:
  struct PendingFrame {
    TimestampNs t_ns = 0;
    FrameObservations observations;
    bool missing = false;
    std::optional<RelativePoseMeasurement> relative_pose;
  };
  void processPending();
  /// Tries the configured start on the buffered window; true once the filter runs.
  bool tryToInitialize();
  bool tryStaticInit();
  bool tryDynamicInit();

  MsckfEstimatorOptions options_;
  std::deque<PendingFrame> pending_;
  FeatureFrontend frontend_;
  std::shared_ptr<RelativePoseSource> relative_poses_;
  MsckfFilter filter_;
  std::vector<ImuSample> init_buffer_;   ///< samples for static initialization
  std::deque<std::pair<TimestampNs, FrameObservations>> init_frames_;  ///< frames of the start window (camera clock)
  std::size_t static_init_rejected_visually_ = 0;  ///< IMU said still, the image said moving
  bool initialized_dynamically_ = false;
  Trajectory trajectory_;
  EstimatorDiagnostics diagnostics_;
  double frontend_ms_ = 0.0, filter_ms_ = 0.0;
  std::size_t frontend_calls_ = 0, filter_calls_ = 0;
  double features_observed_ = 0.0, features_used_ = 0.0, features_rejected_ = 0.0, features_failed_triangulation_ = 0.0;
  double nis_used_ = 0.0, nis_dof_ = 0.0;  ///< accepted features' NIS and its degrees of freedom, summed
  double relative_pose_ms_ = 0.0;
  std::size_t relative_pose_calls_ = 0, relative_pose_applied_ = 0, relative_pose_rejected_ = 0, relative_pose_skipped_ = 0;
  std::size_t failures_seen_ = 0;        ///< filter failures already answered with a source reset
};

}  // namespace ssf
