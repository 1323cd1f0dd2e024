// EuRoC/Kalibr sensor.yaml (camera and IMU readers) on arbitrary bytes.
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "fuzz_support.h"
#include "ssf/datasets/sensor_yaml.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = ssf::fuzz::scratchDir() / "sensor.yaml";
  ssf::fuzz::writeBytes(path, ssf::fuzz::asText(data, size));
  ssf::fuzz::expectOnlyInputError([&] {
    const ssf::CameraCalibration camera = ssf::readCameraSensorYaml(path, "cam0");
    SSF_FUZZ_CHECK(camera.T_B_C.matrix().allFinite());
  });
  ssf::fuzz::expectOnlyInputError([&] {
    const ssf::ImuCalibration imu = ssf::readImuSensorYaml(path, "imu0");
    SSF_FUZZ_CHECK(imu.T_B_I.matrix().allFinite());
  });
  return 0;
}
