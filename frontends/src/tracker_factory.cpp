#include "ssf/frontends/tracker_factory.h"

#include <stdexcept>

#include "ssf/frontends/klt_tracker.h"

namespace ssf {

std::optional<FeatureTrackerType> featureTrackerTypeFromString(const std::string& name) {
  if (name == "klt") return FeatureTrackerType::kKlt;
  return std::nullopt;
}

std::string toString(FeatureTrackerType type) {
  switch (type) {
    case FeatureTrackerType::kKlt: return "klt";
  }
  return "unknown";
}

std::unique_ptr<FeatureTracker> makeFeatureTracker(const FeatureTrackerOptions& options, const CameraModel& camera) {
  switch (options.type) {
    case FeatureTrackerType::kKlt: return std::make_unique<KltTracker>(options.klt, camera);
  }
  throw std::invalid_argument("makeFeatureTracker: unknown tracker type");
}

}  // namespace ssf
