#pragma once
// Sensor rig calibration: camera intrinsics, camera-IMU extrinsic and time offset.
#include <string>

#include "ssf/estimator/camera.h"
#include "ssf/estimator/imu.h"
#include "ssf/core/se3.h"
#include "ssf/core/time.h"

namespace ssf {

struct CameraCalibration {
  std::string name = "cam0";
  CameraIntrinsics intrinsics;
  SE3 T_B_C;                    ///< camera -> body (IMU): p_B = T_B_C * p_C (EuRoC's T_BS)
  double rate_hz = 20.0;        ///< nominal frame rate [Hz]
  TimestampNs time_offset_ns = 0;  ///< td with t_imu = t_cam + td (OpenVINS convention) [ns]
};

struct ImuCalibration {
  std::string name = "imu0";
  ImuNoise noise;
  SE3 T_B_I;                    ///< IMU sensor -> body; identity when B is the IMU (EuRoC)
};

/// What an estimator needs to know about the sensors: the camera it tracks and the IMU.
struct RigCalibration {
  CameraCalibration camera;
  ImuCalibration imu;
};

}  // namespace ssf
