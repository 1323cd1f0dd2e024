#pragma once
// The YAML form of SlidingWindowOptions (config/estimators/sliding_window.yaml): the
// `sliding_window` section of an estimator YAML (other top-level sections, e.g. `msckf`,
// are ignored, so one file can configure every estimator of `ssf compare`). Parsed in
// this one place with range checks (findOptionsProblem); errors are InputError naming
// file, line and the dotted key inside the section. Absent keys keep their defaults;
// sensor calibration is not read here (it comes from the dataset).
#include <filesystem>
#include <string>

#include "ssf/estimator/calibration.h"
#include "ssf/estimator/optimizer/sliding_window_options.h"

namespace ssf::optimizer {

/// Built-in settings with the sensor values of `rig` (noise, extrinsic, time offset, focal length).
SlidingWindowOptions slidingWindowOptionsFor(const RigCalibration& rig);

/// Reads `path` over `defaults` (the mode and sensors the caller chose stay unless the file sets them).
SlidingWindowOptions loadSlidingWindowOptions(const std::filesystem::path& path, SlidingWindowOptions defaults = {});

/// `source_name` is used as the file in errors.
SlidingWindowOptions parseSlidingWindowOptions(const std::string& yaml_text, const std::string& source_name,
                                               SlidingWindowOptions defaults = {});

/// The effective configuration as YAML, every key written (for printing at start-up and round trips).
std::string toYaml(const SlidingWindowOptions& options);

}  // namespace ssf::optimizer
