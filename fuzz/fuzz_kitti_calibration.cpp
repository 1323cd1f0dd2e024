// KITTI raw calibration: the input replaces one of the three calib_*.txt files (first
// byte 'i' imu_to_velo, 'v' velo_to_cam, else cam_to_cam; the other two stay valid),
// then every camera is composed both ways.
#include <cstdio>
#include <cstdlib>

#include "fuzz_support.h"
#include "ssf/datasets/kitti_raw.h"

namespace {

const char* const kImuToVelo =
    "R: 9.999976e-01 7.553071e-04 -2.035826e-03 -7.854027e-04 9.998898e-01 -1.482298e-02 2.024406e-03 "
    "1.482454e-02 9.998881e-01\nT: -8.086759e-01 3.195559e-01 -7.997231e-01\n";
const char* const kVeloToCam =
    "R: 7.533745e-03 -9.999714e-01 -6.166020e-04 1.480249e-02 7.280733e-04 -9.998902e-01 9.998621e-01 "
    "7.523790e-03 1.480755e-02\nT: -4.069766e-03 -7.631618e-02 -2.717806e-01\n";

std::string camToCam() {
  std::string text = "calib_time: 09-Jan-2012 13:57:47\n";
  for (int i = 0; i < 4; ++i) {
    const std::string s = "0" + std::to_string(i);
    text += "S_" + s + ": 1.392000e+03 5.120000e+02\nK_" + s +
            ": 9.597910e+02 0 6.960217e+02 0 9.569251e+02 2.241806e+02 0 0 1\nD_" + s +
            ": -3.691481e-01 1.968681e-01 1.353473e-03 5.677587e-04 -6.770705e-02\nR_" + s +
            ": 1 0 0 0 1 0 0 0 1\nT_" + s + ": 0.5 0 0\nS_rect_" + s + ": 1.242000e+03 3.750000e+02\nR_rect_" + s +
            ": 1 0 0 0 1 0 0 0 1\nP_rect_" + s + ": 7.215377e+02 0 6.095593e+02 4.485728e+01 0 7.215377e+02 " +
            "1.728540e+02 2.163791e-01 0 0 1 2.745884e-03\n";
  }
  return text;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const auto dir = ssf::fuzz::scratchDir() / "calib";
  const std::string_view input = ssf::fuzz::asText(data + 1, size - 1);
  const int which = data[0] == 'i' ? 0 : data[0] == 'v' ? 1 : 2;
  ssf::fuzz::writeBytes(dir / "calib_imu_to_velo.txt", which == 0 ? input : std::string_view(kImuToVelo));
  ssf::fuzz::writeBytes(dir / "calib_velo_to_cam.txt", which == 1 ? input : std::string_view(kVeloToCam));
  const std::string cam = camToCam();
  ssf::fuzz::writeBytes(dir / "calib_cam_to_cam.txt", which == 2 ? input : std::string_view(cam));
  ssf::fuzz::expectOnlyInputError([&] {
    const ssf::KittiCalibration calibration = ssf::readKittiCalibration(dir);
    for (int camera = 0; camera < 4; ++camera) {
      for (const bool rectified : {true, false}) {
        const ssf::CameraCalibration result = ssf::kittiCameraCalibration(calibration, camera, rectified);
        SSF_FUZZ_CHECK(result.intrinsics.width > 0 && result.intrinsics.height > 0);
        SSF_FUZZ_CHECK(result.intrinsics.fx > 0 && result.intrinsics.fy > 0);
        SSF_FUZZ_CHECK(result.T_B_C.matrix().allFinite());
      }
    }
  });
  return 0;
}
