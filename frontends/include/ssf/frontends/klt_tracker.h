#pragma once
// KLT feature tracker: grid corners (GFTT or FAST), pyramidal Lucas-Kanade with a
// forward-backward check, epipolar RANSAC on undistorted points, persistent ids and a
// fixed feature budget. Deterministic: identical frames give identical outputs.
//
// Per frame: (1) optional equalization, (2) one pyramid, reused for the backward check
// and the next frame, (3) LK of the previous frame's features, dropping failures,
// points within border_px of the edge and round trips over fb_threshold_px,
// (4) RANSAC on the survivors, (5) new corners, only in grid cells that lack features
// and away from the features kept, up to max_features.
#include <opencv2/core/mat.hpp>
#include <opencv2/imgproc.hpp>

#include "ssf/estimator/camera.h"
#include "ssf/frontends/feature_tracker.h"
#include "ssf/frontends/klt_options.h"
#include "ssf/frontends/pyramidal_flow.h"

namespace ssf {

class KltTracker final : public FeatureTracker {
 public:
  /// Throws std::invalid_argument when the options are out of range.
  KltTracker(const KltOptions& options, const CameraModel& camera);

  TrackedFrame track(TimestampNs t_ns, const cv::Mat& gray) override;
  void reset() override;

  const KltOptions& options() const { return options_; }
  const CameraModel& camera() const { return camera_; }

 private:
  cv::Mat preprocess(const cv::Mat& gray) const;
  void checkFrame(TimestampNs t_ns, const cv::Mat& gray) const;
  /// Carries the previous features into `frame` (steps 3 and 4).
  void continueTracks(const FlowPyramid& pyramid, TrackedFrame& frame) const;
  /// Adds new features to `frame` (step 5).
  void detectNew(const cv::Mat& image, TrackedFrame& frame);
  TrackedFeature makeFeature(TrackId id, const cv::Point2f& uv, TimestampNs first_t_ns, int length) const;

  KltOptions options_;
  CameraModel camera_;
  cv::Ptr<cv::CLAHE> clahe_;

  bool has_previous_ = false;
  TimestampNs previous_t_ns_ = 0;
  FlowPyramid previous_pyramid_;
  std::vector<TrackedFeature> previous_features_;
  TrackId next_id_ = 0;
};

}  // namespace ssf
