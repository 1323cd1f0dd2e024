#pragma once
// Chooses the feature tracker implementation from options (one switch, one place).
#include <memory>
#include <optional>
#include <string>

#include "ssf/estimator/camera.h"
#include "ssf/frontends/feature_tracker.h"
#include "ssf/frontends/klt_options.h"

namespace ssf {

enum class FeatureTrackerType {
  kKlt,  ///< grid corners + pyramidal Lucas-Kanade (klt_tracker.h)
};

struct FeatureTrackerOptions {
  FeatureTrackerType type = FeatureTrackerType::kKlt;
  KltOptions klt;  ///< used when type == kKlt
};

/// "klt".
std::optional<FeatureTrackerType> featureTrackerTypeFromString(const std::string& name);
std::string toString(FeatureTrackerType type);

/// Throws std::invalid_argument for options out of range.
std::unique_ptr<FeatureTracker> makeFeatureTracker(const FeatureTrackerOptions& options, const CameraModel& camera);

}  // namespace ssf
