#pragma once
// The MSCKF section of an estimator YAML (`ssf run --estimator-config FILE`):
//
//   msckf:                    # every key optional; absent keys keep the built-in value
//     initialization: static  # static | dynamic | auto (msckf_estimator.h)
//     max_clones: 11
//     pixel_noise_px: 1.0
//     triangulation: {max_depth_m: 60.0}
//     relative_pose: {variance_scale: 1.0}   # msckf-learned only
//     static_init: {window_s: 1.0}
//     dynamic_init: {window_s: 1.0}           # dynamic_initializer.h
//     zero_velocity: {enabled: true}          # ZUPT at rest (zero_velocity_detector.h)
//
// Other top-level sections (other estimators' settings) are ignored. Unknown keys
// inside `msckf` and bad values throw InputError naming file, line and key.
// Sensor values (noise, extrinsic, time offset, focal length) come from the rig's
// calibration, never from this file.
#include <string>

#include "ssf/estimator/calibration.h"
#include "ssf/estimator/msckf_estimator.h"

namespace ssf {

/// Built-in settings with the sensor values of `rig`.
MsckfEstimatorOptions msckfOptionsFor(const RigCalibration& rig);

/// Applies the file's `msckf` section to `options` (which carries the sensor values).
void applyMsckfConfig(const std::string& path, MsckfEstimatorOptions& options);

/// The tunable settings as YAML in the form applyMsckfConfig reads, for printing.
std::string msckfConfigYaml(const MsckfEstimatorOptions& options);

}  // namespace ssf
