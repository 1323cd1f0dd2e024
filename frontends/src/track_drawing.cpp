#include "ssf/frontends/track_drawing.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include <opencv2/imgproc.hpp>

namespace ssf {
namespace {

cv::Point toPoint(const Eigen::Vector2d& uv) {
  return {static_cast<int>(std::lround(uv.x())), static_cast<int>(std::lround(uv.y()))};
}

// Red (new) to green (mature), BGR.
cv::Scalar colourOf(int length, int mature_length) {
  const double a = std::clamp(static_cast<double>(length - 1) / static_cast<double>(mature_length - 1), 0.0, 1.0);
  return {0.0, 255.0 * a, 255.0 * (1.0 - a)};
}

}  // namespace

cv::Mat drawTracks(const cv::Mat& image, const TrackedFrame& frame, const TrackedFrame* previous,
                   const TrackDrawingOptions& options) {
  if (options.radius_px < 1 || options.thickness_px < 1 || options.mature_length < 2) {
    throw std::invalid_argument("drawTracks: radius_px, thickness_px must be >= 1 and mature_length >= 2");
  }
  cv::Mat canvas;
  if (image.type() == CV_8UC1) {
    cv::cvtColor(image, canvas, cv::COLOR_GRAY2BGR);
  } else if (image.type() == CV_8UC3) {
    canvas = image.clone();
  } else {
    throw std::invalid_argument("drawTracks: expected a CV_8UC1 or CV_8UC3 image");
  }

  std::unordered_map<TrackId, Eigen::Vector2d> before;
  if (previous != nullptr) {
    for (const TrackedFeature& f : previous->features) before.emplace(f.id, f.uv);
  }
  for (const TrackedFeature& f : frame.features) {
    const cv::Scalar colour = colourOf(f.length, options.mature_length);
    const auto it = before.find(f.id);
    if (it != before.end()) cv::line(canvas, toPoint(it->second), toPoint(f.uv), colour, options.thickness_px);
    cv::circle(canvas, toPoint(f.uv), options.radius_px, colour, options.thickness_px);
    if (options.draw_ids) {
      cv::putText(canvas, std::to_string(f.id), toPoint(f.uv) + cv::Point(options.radius_px + 1, -options.radius_px),
                  cv::FONT_HERSHEY_PLAIN, 0.8, colour, 1);
    }
  }
  return canvas;
}

}  // namespace ssf
