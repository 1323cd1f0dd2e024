#pragma once
// Effects of the IMU kinds on the IMU stream. Window k of a frame label is the set
// of samples with t in (t_{k-1}, t_k] on the IMU clock. Order inside one window:
// temporal shift (resampling the clean stream), then spatial rotation, then noise
// and bias; a missing window is removed from the stream.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "ssf/degradations/labels.h"
#include "ssf/estimator/imu.h"
#include "ssf/core/time.h"

namespace ssf {

/// Clean IMU at time t (linear interpolation of gyro and accelerometer; held
/// constant before the first and after the last sample). `imu` non-empty, increasing t.
ImuSample interpolateImu(const std::vector<ImuSample>& imu, TimestampNs t_ns);

/// Index range [begin, end) of the samples with t in (start_ns, end_ns].
struct SampleRange {
  std::size_t begin = 0;
  std::size_t end = 0;
};
SampleRange samplesInWindow(const std::vector<ImuSample>& imu, TimestampNs start_ns, TimestampNs end_ns);

/// The degraded IMU stream: every labelled window transformed as its label says,
/// missing windows removed, samples outside any labelled window unchanged.
/// `frame_times_imu_ns[k]` is frame k's time on the IMU clock (labels[k] describes
/// window (t_{k-1}, t_k]). Noise comes from CounterRng{seed, kind, k, purpose}.
std::vector<ImuSample> degradeImuStream(const std::vector<ImuSample>& clean,
                                        const std::vector<TimestampNs>& frame_times_imu_ns,
                                        const std::vector<FrameLabel>& labels, std::uint64_t seed);

/// The rotation a spatial_misalignment entry records (Exp of its rx, ry, rz).
Eigen::Matrix3d misalignmentRotation(const AppliedDegradation& entry);

}  // namespace ssf
