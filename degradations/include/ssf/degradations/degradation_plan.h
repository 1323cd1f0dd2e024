#pragma once
// Draws every degradation event of a sequence up front: one FrameLabel per camera
// frame, holding everything needed to reproduce what is done to that frame.
//
// Label parameters per kind (units):
//   occlusion:             x, y, width, height [px, top-left corner and size in the
//                          reference camera's image], fill [grey level]
//   blur_noise:            sigma_x, sigma_y [px], salt_pepper_fraction [-]
//   missing_image:         (none)
//   imu_noise_bias:        accel_noise_std [m/s^2], gyro_bias_x/y/z [rad/s]
//   missing_imu:           (none; the window is (t_{k-1}, t_k] + td of this row and the one before)
//   spatial_misalignment:  angle_deg [deg], rx, ry, rz [rad] rotation vector of R
//                          (degraded = R * clean, for gyro and accelerometer alike)
//   temporal_misalignment: shift_ns [ns] (degraded sample at t = clean IMU at t + shift)
// Every kind of an event longer than one frame also has event_start [frame index].
//
// What is recorded is what was done: a missing image drops that frame's occlusion and
// blur_noise (they cannot be seen), a missing IMU window drops that frame's other IMU
// kinds.
#include <cstdint>
#include <vector>

#include "ssf/degradations/degradation_config.h"
#include "ssf/degradations/labels.h"
#include "ssf/core/time.h"

namespace ssf {

/// Purposes of the random streams (part of every CounterRng key).
enum class RandomPurpose : std::uint64_t {
  kEventStart = 1,   ///< does an event start at this frame, and its parameters
  kPixelNoise = 2,   ///< salt-and-pepper pattern of one frame of one camera
  kSampleNoise = 3,  ///< accelerometer white noise of one IMU window
};

struct PlanInput {
  std::vector<TimestampNs> frame_times_ns;  ///< reference camera (cam0) frame times [ns, camera clock], increasing
  int image_width = 0;                      ///< reference camera image size [px] (> 0 when image kinds are on)
  int image_height = 0;                     ///< [px]
};

/// Pure function of (input, config): the same arguments give the same labels.
/// Throws InputError for an invalid config (see validateDegradationConfig).
std::vector<FrameLabel> planDegradations(const PlanInput& input, const DegradationConfig& config);

}  // namespace ssf
