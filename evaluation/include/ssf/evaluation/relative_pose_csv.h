#pragma once
// Reading the per-frame learned measurement CSV that toCsvRow() writes
// (estimator/include/ssf/estimator/relative_pose_measurement.h):
//   t_prev_ns,t_curr_ns,index,tx,ty,tz,rx,ry,rz,var_tx,...,var_rz,
//   visual_selection,inertial_selection,image_missing,imu_missing,inference_ms
// The header line (bare or '#'-prefixed) is optional. "nan" is accepted for the
// variances, the two selection rates and inference_ms (a vision-only model has no
// inertial mask); times, index and pose must be finite numbers. Selection rates lie in
// [0, 1], the missing flags are 0 or 1, and t_curr_ns > t_prev_ns.
#include <filesystem>
#include <vector>

#include "ssf/estimator/relative_pose_measurement.h"

namespace ssf::evaluation {

/// Throws InputError (file, 1-based line, field name) on any malformed row.
std::vector<RelativePoseMeasurement> readRelativePoseCsv(const std::filesystem::path& path);

}  // namespace ssf::evaluation
