#pragma once
// Visualisation of tracked features, kept out of the trackers themselves.
#include <opencv2/core/mat.hpp>

#include "ssf/frontends/feature_tracker.h"

namespace ssf {

struct TrackDrawingOptions {
  int radius_px = 3;          ///< circle radius of a feature [px], >= 1
  int thickness_px = 1;       ///< line thickness [px], >= 1
  int mature_length = 10;     ///< tracks this long or longer are drawn fully green [frames], >= 2
  bool draw_ids = false;      ///< write each track id beside its feature
};

/// A BGR copy of `image` (CV_8UC1 or CV_8UC3) with the features of `frame`: new tracks
/// red, shading to green as they reach mature_length. When `previous` is given, a line
/// joins each feature to where the same track was in `previous` (the flow).
cv::Mat drawTracks(const cv::Mat& image, const TrackedFrame& frame, const TrackedFrame* previous = nullptr,
                   const TrackDrawingOptions& options = {});

}  // namespace ssf
