#pragma once
// What training and inference do identically to raw sensor data before the network
// sees it (torch-free): images resized to the network input, IMU windows resampled
// to a fixed sample count. One implementation, so train and test inputs cannot drift.
#include <vector>

#include <opencv2/core/mat.hpp>

#include "ssf/estimator/imu.h"
#include "ssf/learned/network_config.h"

namespace ssf::learned {

/// Channels per resampled IMU sample: gyro (3, rad/s), accel (3, m/s^2), window length (1, s).
/// The window length tells the network how long the interval was, so 10 Hz and 20 Hz
/// camera rates (and dropped frames) fit one model.
inline constexpr int kImuChannels = 7;

/// 8-bit image at the network resolution, gray (CV_8UC1) or BGR (CV_8UC3) as configured.
/// An empty input gives zeros (the missing-image convention of degraded_sequence.h).
cv::Mat toNetworkImage(const cv::Mat& image, const VisualEncoderConfig& config);

/// Linear interpolation of the samples of window (t_begin, t_end] at `count` evenly
/// spaced times t_begin + (i + 1) (t_end - t_begin) / count, clamped to the first and
/// last sample; row-major count x kImuChannels. An empty window gives zero gyro and
/// accel (the missing-window convention). Samples outside the window are ignored.
std::vector<float> resampleImuWindow(const std::vector<ImuSample>& samples, TimestampNs t_begin, TimestampNs t_end,
                                     int count);

}  // namespace ssf::learned
