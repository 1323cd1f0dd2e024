#pragma once
// EuRoC / Kalibr `sensor.yaml` files: camera and IMU calibration.
//
// Camera keys (EuRoC ASL):
//   T_BS: {cols: 4, rows: 4, data: [16 numbers, row-major]}  sensor -> body (p_B = T_BS p_S)
//   rate_hz: 20
//   resolution: [width, height]                 [px]
//   camera_model: pinhole                       (the only model supported)
//   intrinsics: [fu, fv, cu, cv]                [px]
//   distortion_model: radial-tangential | radtan | equidistant | none
//   distortion_coefficients: [k1, k2, p1, p2] (radtan) | [k1, k2, k3, k4] (equidistant) | [] (none)
//   timeshift_cam_imu: 0.0   optional, [s]; Kalibr's key and convention, t_imu = t_cam + shift
//                            (= CameraCalibration::time_offset_ns). Absent means 0.
// IMU keys: T_BS, rate_hz, gyroscope_noise_density [rad/s/sqrt(Hz)], gyroscope_random_walk
//   [rad/s^2/sqrt(Hz)], accelerometer_noise_density [m/s^2/sqrt(Hz)], accelerometer_random_walk
//   [m/s^3/sqrt(Hz)]. Optional: accelerometer_range [m/s^2] and gyroscope_range [rad/s],
//   the full-scale range per axis; readings beyond it are refused (imu_limits.h).
//
// Every parse error is an InputError naming the file, the 1-based YAML line and the key
// (nested keys as "T_BS.data"). OpenCV's "%YAML:1.0" first line is accepted.
#include <filesystem>
#include <string>

#include "ssf/datasets/imu_limits.h"
#include "ssf/estimator/calibration.h"

namespace ssf {

/// Reads a camera sensor.yaml; `name` becomes CameraCalibration::name (e.g. "cam0").
CameraCalibration readCameraSensorYaml(const std::filesystem::path& path, const std::string& name = "cam0");
/// Reads an IMU sensor.yaml; `name` becomes ImuCalibration::name.
ImuCalibration readImuSensorYaml(const std::filesystem::path& path, const std::string& name = "imu0");

/// Same as the readers, from text; `file_label` is the file name used in errors.
CameraCalibration parseCameraSensorYaml(const std::string& text, const std::string& file_label,
                                        const std::string& name = "cam0");
ImuCalibration parseImuSensorYaml(const std::string& text, const std::string& file_label,
                                  const std::string& name = "imu0");

/// The plausibility limits an IMU sensor.yaml states (accelerometer_range,
/// gyroscope_range; positive numbers), the generous defaults for those it does not.
ImuLimits readImuLimits(const std::filesystem::path& path);
ImuLimits parseImuLimits(const std::string& text, const std::string& file_label);

/// The sensor.yaml text; numbers are printed in their shortest exact form, so parsing the
/// text gives back the same values (rotations to the last bit or two of re-orthonormalization).
std::string cameraSensorYamlText(const CameraCalibration& calibration);
std::string imuSensorYamlText(const ImuCalibration& calibration);

/// Writes the text above atomically.
void writeCameraSensorYaml(const CameraCalibration& calibration, const std::filesystem::path& path);
void writeImuSensorYaml(const ImuCalibration& calibration, const std::filesystem::path& path);

}  // namespace ssf
