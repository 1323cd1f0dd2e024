#include "ssf/frontends/pyramidal_flow.h"

#include <cmath>
#include <limits>

#include <opencv2/video/tracking.hpp>

namespace ssf {
namespace {

cv::Size windowOf(const KltOptions& options) { return {options.lk_window_px, options.lk_window_px}; }

cv::TermCriteria termination(const KltOptions& options) {
  return {cv::TermCriteria::COUNT | cv::TermCriteria::EPS, options.lk_max_iterations, options.lk_epsilon_px};
}

}  // namespace

FlowPyramid buildFlowPyramid(const cv::Mat& gray, const KltOptions& options) {
  FlowPyramid pyramid;
  buildFlowPyramidInto(gray, options, pyramid);
  return pyramid;
}

void buildFlowPyramidInto(const cv::Mat& gray, const KltOptions& options, FlowPyramid& pyramid) {
  // tryReuseInputImage = false: the pyramid is kept for the next frame, so it must not
  // alias a buffer the caller may overwrite.
  cv::buildOpticalFlowPyramid(gray, pyramid, windowOf(options), options.lk_pyramid_levels,
                              /*withDerivatives=*/true, cv::BORDER_REFLECT_101, cv::BORDER_CONSTANT,
                              /*tryReuseInputImage=*/false);
}

FlowResult trackPyramidalLk(const FlowPyramid& from, const FlowPyramid& to, const std::vector<cv::Point2f>& points,
                            const KltOptions& options) {
  FlowResult result;
  if (points.empty()) return result;
  std::vector<float> errors;
  result.points = points;  // the start of the search (no flow prediction)
  cv::calcOpticalFlowPyrLK(from, to, points, result.points, result.ok, errors, windowOf(options),
                           options.lk_pyramid_levels, termination(options), /*flags=*/0,
                           options.lk_min_eigenvalue);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!std::isfinite(result.points[i].x) || !std::isfinite(result.points[i].y)) result.ok[i] = 0;
  }
  return result;
}

FlowResult refinePyramidalLk(const FlowPyramid& from, const FlowPyramid& to, const std::vector<cv::Point2f>& from_points,
                             const std::vector<cv::Point2f>& guesses, int levels, const KltOptions& options) {
  FlowResult result;
  if (from_points.empty()) return result;
  std::vector<float> errors;
  result.points = guesses;
  cv::calcOpticalFlowPyrLK(from, to, from_points, result.points, result.ok, errors, windowOf(options), levels,
                           termination(options), cv::OPTFLOW_USE_INITIAL_FLOW, options.lk_min_eigenvalue);
  for (std::size_t i = 0; i < from_points.size(); ++i) {
    if (!std::isfinite(result.points[i].x) || !std::isfinite(result.points[i].y)) result.ok[i] = 0;
  }
  return result;
}

std::vector<float> forwardBackwardErrors(const FlowPyramid& prev, const FlowPyramid& cur,
                                         const std::vector<cv::Point2f>& prev_points,
                                         const std::vector<cv::Point2f>& cur_points, const KltOptions& options) {
  const FlowResult back = trackPyramidalLk(cur, prev, cur_points, options);
  std::vector<float> errors(cur_points.size(), std::numeric_limits<float>::infinity());
  for (std::size_t i = 0; i < cur_points.size(); ++i) {
    if (back.ok[i] != 0) {
      const cv::Point2f d = back.points[i] - prev_points[i];
      errors[i] = std::sqrt(d.x * d.x + d.y * d.y);
    }
  }
  return errors;
}

}  // namespace ssf
