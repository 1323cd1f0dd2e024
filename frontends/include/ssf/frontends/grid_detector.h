#pragma once
// Corner detection on a grid: only cells that lack features are searched, and a mask
// keeps new corners away from the features already tracked.
#include <vector>

#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

#include "ssf/frontends/klt_options.h"

namespace ssf {

/// Grid geometry of the detector: ceil(width / cell) x ceil(height / cell) cells, and the
/// number of features a cell is meant to hold, ceil(max_features / cells).
struct DetectionGrid {
  int cols = 0;
  int rows = 0;
  int cell_size_px = 0;
  int per_cell = 0;

  DetectionGrid(int width, int height, const KltOptions& options);
  int cellCount() const { return cols * rows; }
  /// Index (row-major) of the cell holding `p` (clamped to the grid).
  int cellOf(const cv::Point2f& p) const;
};

/// Zeroes the pixels of `mask` (CV_8UC1) in the filled disc of `radius` around `p`, exactly
/// as cv::circle draws it with 4 fractional bits [px].
void clearDisc(cv::Mat& mask, const cv::Point2f& p, double radius);

/// At most `budget` new corners of `gray` (CV_8UC1), searched only in cells holding fewer
/// than grid.per_cell of `existing`, at least options.min_distance_px from `existing` and
/// from each other, and options.border_px from the image edge. The strongest are kept;
/// the order (response descending, then row, then column) is deterministic.
std::vector<cv::Point2f> detectGridCorners(const cv::Mat& gray, const std::vector<cv::Point2f>& existing, int budget,
                                           const KltOptions& options);

}  // namespace ssf
