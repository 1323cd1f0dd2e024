#include "ssf/frontends/klt_observation_source.h"

#include <stdexcept>
#include <utility>

#include <opencv2/imgproc.hpp>

namespace ssf {

cv::Mat wrapImage(const Image& image) {
  if (image.empty()) throw std::invalid_argument("wrapImage: empty image");
  int type = 0;
  if (image.channels == 1) {
    type = CV_8UC1;
  } else if (image.channels == 3) {
    type = CV_8UC3;
  } else {
    throw std::invalid_argument("wrapImage: unsupported channel count " + std::to_string(image.channels));
  }
  const std::size_t stride = image.stride != 0 ? image.stride : static_cast<std::size_t>(image.width * image.channels);
  // cv::Mat takes a non-const pointer; the tracker only reads the pixels.
  return cv::Mat(image.height, image.width, type, const_cast<std::uint8_t*>(image.data), stride);
}

TrackerObservationSource::TrackerObservationSource(std::unique_ptr<FeatureTracker> tracker)
    : tracker_(std::move(tracker)) {
  if (!tracker_) throw std::invalid_argument("TrackerObservationSource: null tracker");
}

FrameObservations TrackerObservationSource::operator()(const FrameInput& frame) {
  if (frame.image.empty()) return {};
  cv::Mat gray = wrapImage(frame.image);
  if (gray.channels() == 3) {
    cv::Mat converted;
    cv::cvtColor(gray, converted, cv::COLOR_BGR2GRAY);
    gray = converted;
  }
  const TrackedFrame tracked = tracker_->track(frame.t_ns, gray);
  FrameObservations observations;
  observations.reserve(tracked.features.size());
  for (const TrackedFeature& feature : tracked.features) {
    observations.push_back(FeatureObservation{feature.id, feature.xn});
  }
  ++stats_.frames;
  stats_.observations += observations.size();
  stats_.last = tracked.stats;
  return observations;
}

}  // namespace ssf
