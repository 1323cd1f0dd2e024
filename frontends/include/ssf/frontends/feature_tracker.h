#pragma once
// The feature front-end interface: one grayscale frame in, the tracked features out.
// Implementations are chosen from options by makeFeatureTracker (tracker_factory.h);
// drawing lives outside the trackers (track_drawing.h).
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "ssf/core/time.h"

namespace ssf {

/// Persistent track identifier: strictly increasing over the life of one tracker and
/// never reused, also not after reset().
using TrackId = std::uint64_t;

/// One feature observed in the current frame.
struct TrackedFeature {
  TrackId id = 0;                                    ///< persistent track id
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();      ///< distorted pixel, OpenCV convention (pixel centres at integers) [px]
  Eigen::Vector2d xn = Eigen::Vector2d::Zero();      ///< undistorted normalized coordinates (x/z, y/z) [-]
  int length = 1;                                    ///< frames this track was observed in, the current one included [frames]
  TimestampNs first_t_ns = 0;                        ///< time of the frame the track was detected in; age = t_ns - first_t_ns [ns]
};

/// What happened to the tracks of the previous frame and how many were added.
struct TrackingStats {
  int tracked = 0;           ///< tracks carried over from the previous frame [features]
  int detected = 0;          ///< new tracks started in this frame [features]
  int lost_flow = 0;         ///< optical flow failed or the point left the image [features]
  int rejected_fb = 0;       ///< dropped by the forward-backward check [features]
  int rejected_ransac = 0;   ///< dropped as epipolar outliers [features]
  int rejected_anchor = 0;   ///< dropped because the anchor-patch refinement failed or moved too far [features]
  int reanchored = 0;        ///< kept at the frame-to-frame position and re-anchored there after a failed refinement [features]
};

struct TrackedFrame {
  TimestampNs t_ns = 0;                  ///< time of the frame [ns], camera clock
  std::vector<TrackedFeature> features;  ///< sorted by ascending id (carried tracks first, then new ones)
  std::vector<TrackId> lost_ids;         ///< ids of the previous frame not continued here, ascending
  TrackingStats stats;
};

/// Not thread-safe: call from one thread with frames in increasing time. A missing
/// frame is simply not passed; the next call tracks from the last frame seen.
class FeatureTracker {
 public:
  virtual ~FeatureTracker() = default;

  /// `gray` is CV_8UC1 of the camera's size. Throws std::invalid_argument for another
  /// type or size, or for a time not after the previous frame's.
  virtual TrackedFrame track(TimestampNs t_ns, const cv::Mat& gray) = 0;

  /// Forgets every track (e.g. after a filter re-initialization). Ids keep increasing.
  virtual void reset() = 0;
};

}  // namespace ssf
