#pragma once
// Pyramidal Lucas-Kanade steps of the KLT tracker, on pyramids built once per frame
// so the forward pass, the backward check and the next frame share them.
#include <vector>

#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

#include "ssf/frontends/klt_options.h"

namespace ssf {

/// Image pyramid with precomputed derivatives, as cv::buildOpticalFlowPyramid makes it.
using FlowPyramid = std::vector<cv::Mat>;

/// Pyramid of `gray` (CV_8UC1) for the window and level count of `options`.
/// The pyramid owns its pixels (it does not alias `gray`).
FlowPyramid buildFlowPyramid(const cv::Mat& gray, const KltOptions& options);

/// The same into `pyramid`, whose buffers are reused where their sizes match (a pyramid
/// of a frame no longer needed: allocating fresh pages every frame cost a twentieth of
/// the tracker). `pyramid` must not share its pixels with any other pyramid.
void buildFlowPyramidInto(const cv::Mat& gray, const KltOptions& options, FlowPyramid& pyramid);

struct FlowResult {
  std::vector<cv::Point2f> points;  ///< tracked positions in `to` [px]
  std::vector<unsigned char> ok;    ///< 1 where LK converged, 0 where it failed
};

/// Tracks `points` of `from` into `to`, starting from the same coordinates.
FlowResult trackPyramidalLk(const FlowPyramid& from, const FlowPyramid& to, const std::vector<cv::Point2f>& points,
                            const KltOptions& options);

/// Lucas-Kanade of `from_points` (in `from`) into `to`, starting at `guesses` instead of at
/// the same coordinates, on pyramid levels 0..`levels` only (0: the full image alone: the
/// guess must be within about lk_window_px / 4 of the match). For refining a match made
/// elsewhere, e.g. against an older frame's patch (klt_tracker.h, anchor refinement).
FlowResult refinePyramidalLk(const FlowPyramid& from, const FlowPyramid& to, const std::vector<cv::Point2f>& from_points,
                             const std::vector<cv::Point2f>& guesses, int levels, const KltOptions& options);

/// Round-trip error of each match prev_points[i] -> cur_points[i]: cur_points are tracked
/// back into `prev` (starting at cur_points) and compared with prev_points. +infinity
/// where the backward flow fails. [px]
std::vector<float> forwardBackwardErrors(const FlowPyramid& prev, const FlowPyramid& cur,
                                         const std::vector<cv::Point2f>& prev_points,
                                         const std::vector<cv::Point2f>& cur_points, const KltOptions& options);

}  // namespace ssf
