#pragma once
// The MSCKF as an Estimator (estimator.h): a feature front end given as a function
// (image -> observations, e.g. the KLT tracker of frontends/, which estimator/ must
// not depend on) feeding MsckfFilter. Static initialization unless initialized from
// a known state. A frame waits (observations kept) until the IMU reaches its IMU
// time t_cam + td, so a positive time offset larger than the IMU period works with
// the runner's bracketing; its pose enters the trajectory then. Not thread-safe.
#include <chrono>
#include <deque>
#include <functional>
#include <vector>

#include "ssf/estimator/estimator.h"
#include "ssf/estimator/feature_observation.h"
#include "ssf/estimator/msckf_filter.h"
#include "ssf/estimator/static_initializer.h"

namespace ssf {

/// Turns a present frame into undistorted normalized observations with track ids.
/// Called for every frame with an image, also before initialization, so tracks persist.
using FeatureFrontend = std::function<FrameObservations(const FrameInput&)>;

struct MsckfEstimatorOptions {
  MsckfOptions filter;              ///< the filter
  StaticInitOptions static_init;    ///< used unless initialized from a known state
};

class MsckfEstimator final : public Estimator {
 public:
  MsckfEstimator(MsckfEstimatorOptions options, FeatureFrontend frontend);

  std::string name() const override { return "msckf"; }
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
  };
  void processPending();

  MsckfEstimatorOptions options_;
  std::deque<PendingFrame> pending_;
  FeatureFrontend frontend_;
  MsckfFilter filter_;
  std::vector<ImuSample> init_buffer_;   ///< samples for static initialization
  Trajectory trajectory_;
  EstimatorDiagnostics diagnostics_;
  double frontend_ms_ = 0.0, filter_ms_ = 0.0;
  std::size_t frontend_calls_ = 0, filter_calls_ = 0;
  double features_observed_ = 0.0, features_used_ = 0.0, features_rejected_ = 0.0;
};

}  // namespace ssf
