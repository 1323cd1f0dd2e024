#pragma once
// KLT feature tracker: grid corners (GFTT or FAST), pyramidal Lucas-Kanade with a
// forward-backward check, epipolar RANSAC on undistorted points, persistent ids and a
// fixed feature budget. Deterministic: identical frames give identical outputs.
//
// Per frame: (1) optional equalization, (2) one pyramid, reused for the backward check
// and the next frame, (3) LK of the previous frame's features, dropping failures,
// points within border_px of the edge and round trips over fb_threshold_px,
// (3b) anchor refinement: LK again from each track's anchor patch (the frame it was
// detected or last re-anchored in), started at the frame-to-frame result; tracks it
// moves by more than anchor_max_correction_px are dropped,
// (4) RANSAC on the survivors, (5) new corners, only in grid cells that lack features
// and away from the features kept, up to max_features.
#include <cstdint>
#include <deque>
#include <memory>
#include <utility>

#include <opencv2/core/mat.hpp>
#include <opencv2/imgproc.hpp>

#include "ssf/estimator/camera.h"
#include "ssf/frontends/affine_refinement.h"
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
  /// Where a track's patch is taken from for the anchor refinement.
  struct TrackAnchor {
    std::uint64_t frame = 0;  ///< frame_index_ of the anchor frame
    cv::Point2f uv;           ///< the track's position there [px]
    Eigen::Matrix2d A = Eigen::Matrix2d::Identity();  ///< last affine patch deformation (anchor_affine)
    std::shared_ptr<const AffineTemplate> patch;      ///< built at the first affine refinement, then reused
  };

  /// Carries the previous features into `frame` (steps 3, 3b and 4), with their anchors.
  void continueTracks(const FlowPyramid& pyramid, TrackedFrame& frame, std::vector<TrackAnchor>& anchors) const;
  /// Step 3b on the kept tracks' `anchors` (copies, updated: deformation and template)
  /// whose frame-to-frame positions are `points` (refined in place); returns the indices
  /// that pass. `reanchor` gets 1 where the refinement failed and the track is kept at its
  /// frame-to-frame position.
  std::vector<std::size_t> refineAgainstAnchors(const FlowPyramid& pyramid, std::vector<TrackAnchor>& anchors,
                                                std::vector<cv::Point2f>& points, std::vector<unsigned char>& reanchor,
                                                TrackingStats& stats) const;
  /// The affine refinement of one track against its anchor frame's image; false where it fails.
  bool refineAffine(const cv::Mat& anchor_image, const cv::Mat& image, TrackAnchor& anchor, cv::Point2f& point) const;
  /// Translation-only LK of the tracks `group` (indices of `anchors`) against their common
  /// anchor frame; 1 where it passes.
  std::vector<unsigned char> refineTranslation(const FlowPyramid& anchor, const FlowPyramid& pyramid,
                                               const std::vector<std::size_t>& group,
                                               const std::vector<TrackAnchor>& anchors,
                                               std::vector<cv::Point2f>& points) const;
  const FlowPyramid* anchorPyramid(std::uint64_t frame) const;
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
  std::vector<TrackAnchor> previous_anchors_;  ///< aligned with previous_features_
  /// Pyramids of the frames that anchors refer to, oldest first (at most anchor_max_age_frames + 1).
  std::deque<std::pair<std::uint64_t, FlowPyramid>> anchor_pyramids_;
  FlowPyramid spare_pyramid_;  ///< a pyramid no frame refers to any more: the next one's buffers
  std::uint64_t frame_index_ = 0;  ///< frames tracked so far
  TrackId next_id_ = 0;
};

}  // namespace ssf
