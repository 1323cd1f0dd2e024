#pragma once
// Glue between a feature tracker (frontends/) and the MSCKF (estimator/), which must
// not depend on OpenCV: wraps the estimator's Image in a cv::Mat header (no copy),
// tracks it and hands back the tracker's persistent ids with undistorted normalized
// coordinates. Use as the MsckfEstimator's FeatureFrontend:
//   auto source = std::make_shared<TrackerObservationSource>(makeFeatureTracker(o, camera));
//   MsckfEstimator msckf(options, [source](const FrameInput& f) { return (*source)(f); });
// Not thread-safe (the tracker is not).
#include <cstddef>
#include <memory>

#include <opencv2/core/mat.hpp>

#include "ssf/estimator/estimator.h"
#include "ssf/core/feature_frontend.h"
#include "ssf/frontends/feature_tracker.h"

namespace ssf {

/// Per-frame counts of the last tracked frame, for diagnostics.
struct ObservationSourceStats {
  std::size_t frames = 0;            ///< frames tracked so far [frames]
  std::size_t observations = 0;      ///< observations handed out so far [features]
  TrackingStats last;                ///< the tracker's stats of the last frame
};

/// A cv::Mat header over the Image's pixels (no copy); CV_8UC1 or CV_8UC3.
/// Throws std::invalid_argument for an empty image or another channel count.
cv::Mat wrapImage(const Image& image);

class TrackerObservationSource {
 public:
  /// Throws std::invalid_argument for a null tracker.
  explicit TrackerObservationSource(std::unique_ptr<FeatureTracker> tracker);

  /// Observations of a present frame (colour frames are converted to gray first);
  /// an empty list for a missing frame, which is not passed to the tracker.
  FrameObservations operator()(const FrameInput& frame);

  const ObservationSourceStats& stats() const { return stats_; }

 private:
  std::unique_ptr<FeatureTracker> tracker_;
  ObservationSourceStats stats_;
};

}  // namespace ssf
