#pragma once
// In-memory description of a recorded (or simulated) sequence. IMU and ground
// truth are small and held in memory; images are listed by path and loaded lazily,
// so a 5,000-frame sequence costs a few hundred kilobytes, not gigabytes.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "ssf/estimator/calibration.h"
#include "ssf/estimator/imu.h"
#include "ssf/core/se3.h"
#include "ssf/core/time.h"

namespace ssf {

/// One camera frame, listed but not loaded.
struct FrameRef {
  TimestampNs t_ns = 0;     ///< [ns], camera clock
  std::string image_path;   ///< absolute or relative to the working directory
};

struct CameraStream {
  CameraCalibration calibration;
  std::vector<FrameRef> frames;  ///< strictly increasing t_ns

  /// Loads frame i from disk (grayscale unless `color`). Throws InputError naming
  /// the file when it is missing or unreadable.
  cv::Mat loadImage(std::size_t i, bool color = false) const;
};

/// Ground-truth body state; velocity and biases are present only when the source has them.
struct GroundTruthState {
  TimestampNs t_ns = 0;
  SE3 T_W_B;                                                ///< body -> world
  std::optional<Eigen::Vector3d> v_W;                       ///< [m/s]
  std::optional<Eigen::Vector3d> gyro_bias;                 ///< [rad/s]
  std::optional<Eigen::Vector3d> accel_bias;                ///< [m/s^2]
};

struct Sequence {
  std::string name;                       ///< e.g. "V1_01_easy"
  std::string root;                       ///< folder it was read from
  std::vector<CameraStream> cameras;      ///< cam0 first
  std::vector<ImuSample> imu;             ///< strictly increasing t_ns
  ImuCalibration imu_calibration;
  std::vector<GroundTruthState> ground_truth;  ///< strictly increasing t_ns; may be empty
};

}  // namespace ssf
