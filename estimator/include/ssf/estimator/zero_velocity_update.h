#pragma once
// The zero-velocity update (ZUPT) of the MSCKF: at rest the velocity is a
// measurement, v_W = 0, and the mean gyro reading measures the gyro bias.
#include <vector>

#include "ssf/estimator/imu.h"
#include "ssf/estimator/msckf_state.h"
#include "ssf/estimator/zero_velocity_detector.h"

namespace ssf {

/// Applies v_W = 0 (std from the accelerometer noise integrated over `interval_s`)
/// and, with options.update_gyro_bias and samples, mean(gyro) = b_g (std of the mean
/// of the gyro white noise over the samples). Returns false when the update failed.
bool zeroVelocityUpdate(MsckfState& state, const std::vector<ImuSample>& samples, double interval_s,
                        const ImuNoise& noise, const ZeroVelocityOptions& options);

}  // namespace ssf
