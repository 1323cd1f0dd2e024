// EuRoC ASL reader: the input becomes one of the three data.csv files of a small,
// otherwise valid mav0/ folder (first byte 'i' imu0, 'c' cam0, else the ground truth),
// read with readEurocAsl.
#include <cstdio>
#include <cstdlib>

#include "fuzz_support.h"
#include "ssf/datasets/euroc.h"

namespace {

const char* const kImuYaml =
    "%YAML:1.0\nsensor_type: imu\nT_BS:\n  cols: 4\n  rows: 4\n  data: [1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, "
    "0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]\nrate_hz: 200\ngyroscope_noise_density: 1.6968e-04\n"
    "gyroscope_random_walk: 1.9393e-05\naccelerometer_noise_density: 2.0000e-3\naccelerometer_random_walk: 3.0000e-3\n";
const char* const kCamYaml =
    "%YAML:1.0\nsensor_type: camera\nT_BS:\n  cols: 4\n  rows: 4\n  data: [0.0148655429818, -0.999880929698, "
    "0.00414029679422, -0.0216401454975, 0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768, "
    "-0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949, 0.0, 0.0, 0.0, 1.0]\nrate_hz: 20\n"
    "resolution: [752, 480]\ncamera_model: pinhole\nintrinsics: [458.654, 457.296, 367.215, 248.375]\n"
    "distortion_model: radial-tangential\ndistortion_coefficients: [-0.28340811, 0.07395907, 0.00019359, "
    "1.76187114e-05]\n";
const char* const kImuCsv =
    "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],a_RS_S_x [m s^-2],"
    "a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n"
    "1403715273262142976,-0.0991,0.1383,0.0258,8.1476,-0.3760,-2.4926\n"
    "1403715273267142912,-0.0999,0.1376,0.0244,8.1068,-0.3596,-2.5580\n";
const char* const kCamCsv =
    "#timestamp [ns],filename\n1403715273262142976,1403715273262142976.png\n";
const char* const kGroundTruthCsv =
    "#timestamp,p_x,p_y,p_z,q_w,q_x,q_y,q_z,v_x,v_y,v_z,bw_x,bw_y,bw_z,ba_x,ba_y,ba_z\n"
    "1403715273262142976,0.878612,2.142470,0.947262,0.060514,-0.828459,-0.058956,-0.553641,0.009474,-0.014009,"
    "-0.002145,-0.002229,0.020700,0.076350,-0.012492,0.547666,0.069073\n";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const auto root = ssf::fuzz::scratchDir() / "euroc";
  const auto mav0 = root / "mav0";
  static const bool layout_written = [&] {
    ssf::fuzz::writeBytes(mav0 / "imu0" / "sensor.yaml", kImuYaml);
    ssf::fuzz::writeBytes(mav0 / "cam0" / "sensor.yaml", kCamYaml);
    ssf::fuzz::writeBytes(mav0 / "cam0" / "data" / "1403715273262142976.png", "not decoded");
    return true;
  }();
  (void)layout_written;
  const std::string_view input = ssf::fuzz::asText(data + 1, size - 1);
  const int which = data[0] == 'i' ? 0 : data[0] == 'c' ? 1 : 2;
  ssf::fuzz::writeBytes(mav0 / "imu0" / "data.csv", which == 0 ? input : std::string_view(kImuCsv));
  ssf::fuzz::writeBytes(mav0 / "cam0" / "data.csv", which == 1 ? input : std::string_view(kCamCsv));
  ssf::fuzz::writeBytes(mav0 / "state_groundtruth_estimate0" / "data.csv",
                        which == 2 ? input : std::string_view(kGroundTruthCsv));
  ssf::fuzz::expectOnlyInputError([&] {
    const ssf::Sequence sequence = ssf::readEurocAsl(root);
    SSF_FUZZ_CHECK(!sequence.imu.empty());
    for (std::size_t i = 1; i < sequence.imu.size(); ++i) SSF_FUZZ_CHECK(sequence.imu[i].t_ns > sequence.imu[i - 1].t_ns);
    for (std::size_t i = 1; i < sequence.ground_truth.size(); ++i) {
      SSF_FUZZ_CHECK(sequence.ground_truth[i].t_ns > sequence.ground_truth[i - 1].t_ns);
    }
  });
  return 0;
}
