#pragma once
// The YAML form of FeatureTrackerOptions (config/frontends/*.yaml), parsed in this one
// place with range checks; errors are InputError naming file, line and key.
//
//   type: klt            # the implementation (tracker_factory.h)
//   klt:                 # any KltOptions field by its C++ name; absent fields keep defaults
//     max_features: 200
//     detector: fast     # gftt | fast
//     equalization: none # none | histogram | clahe
#include <filesystem>
#include <string>

#include "ssf/frontends/tracker_factory.h"

namespace ssf {

FeatureTrackerOptions loadFeatureTrackerOptions(const std::filesystem::path& path);

/// `source_name` is used as the file in errors.
FeatureTrackerOptions parseFeatureTrackerOptions(const std::string& yaml_text, const std::string& source_name);

/// The effective configuration as YAML in the form parseFeatureTrackerOptions reads
/// (every field written), for printing at start-up and for round trips.
std::string toYaml(const FeatureTrackerOptions& options);

}  // namespace ssf
