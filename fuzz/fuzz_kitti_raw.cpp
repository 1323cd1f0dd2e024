// readKittiRaw on a small drive whose oxts/timestamps.txt (first byte 'o') or
// image_00/timestamps.txt (else) is the input: exercises the reordering and
// de-duplication of oxts packets, the layout choice and the image listing.
#include <cstdio>
#include <cstdlib>

#include "fuzz_support.h"
#include "ssf/datasets/kitti_raw.h"

namespace {

constexpr int kPackets = 6;

const char* const kCalibRigid = "R: 1 0 0 0 1 0 0 0 1\nT: 0.1 0.2 0.3\n";

std::string camToCam() {
  std::string text;
  for (int i = 0; i < 4; ++i) {
    const std::string s = "0" + std::to_string(i);
    text += "S_" + s + ": 1392 512\nK_" + s + ": 959.8 0 696.0 0 956.9 224.2 0 0 1\nD_" + s +
            ": -0.37 0.2 0.001 0.0005 -0.07\nR_" + s + ": 1 0 0 0 1 0 0 0 1\nT_" + s + ": 0.5 0 0\nS_rect_" + s +
            ": 1242 375\nR_rect_" + s + ": 1 0 0 0 1 0 0 0 1\nP_rect_" + s + ": 721.5 0 609.6 44.9 0 721.5 172.9 0.2 0 0 1 0.003\n";
  }
  return text;
}

std::string stamps(int count) {
  std::string text;
  for (int i = 0; i < count; ++i) {
    char line[64];
    std::snprintf(line, sizeof(line), "2011-09-26 13:02:%02d.%09d\n", 25 + i / 10, 100'000'000 * (i % 10));
    text += line;
  }
  return text;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const auto day = ssf::fuzz::scratchDir() / "2011_09_26";
  const auto drive = day / "2011_09_26_drive_0001_sync";
  static const bool layout_written = [&] {
    ssf::fuzz::writeBytes(day / "calib_imu_to_velo.txt", kCalibRigid);
    ssf::fuzz::writeBytes(day / "calib_velo_to_cam.txt", kCalibRigid);
    ssf::fuzz::writeBytes(day / "calib_cam_to_cam.txt", camToCam());
    for (int i = 0; i < kPackets; ++i) {
      char name[32];
      std::snprintf(name, sizeof(name), "%010d", i);
      char packet[512];
      std::snprintf(packet, sizeof(packet),
                    "%.9f 8.4342971 116.43 0.03 0.009 %.3f 1 2 3 0 0 0.1 0.2 9.81 0 0 9.81 0.01 0.02 0.03 0 0 0 "
                    "0.05 0.03 4 10 4 4 0\n",
                    49.015 + 1e-6 * i, -2.6 + 0.01 * i);
      ssf::fuzz::writeBytes(drive / "oxts" / "data" / (std::string(name) + ".txt"), packet);
      ssf::fuzz::writeBytes(drive / "image_00" / "data" / (std::string(name) + ".png"), "not decoded");
    }
    return true;
  }();
  (void)layout_written;
  const std::string_view input = ssf::fuzz::asText(data + 1, size - 1);
  const bool oxts = data[0] == 'o';
  const std::string valid = stamps(kPackets);
  ssf::fuzz::writeBytes(drive / "oxts" / "timestamps.txt", oxts ? input : std::string_view(valid));
  ssf::fuzz::writeBytes(drive / "image_00" / "timestamps.txt", oxts ? std::string_view(valid) : input);
  ssf::fuzz::expectOnlyInputError([&] {
    ssf::KittiRawReport report;
    const ssf::Sequence sequence = ssf::readKittiRaw(drive, {}, &report);
    SSF_FUZZ_CHECK(!sequence.imu.empty());
    SSF_FUZZ_CHECK(sequence.imu.size() + report.oxts_duplicates_dropped == report.oxts_packets);
    SSF_FUZZ_CHECK(sequence.ground_truth.size() == sequence.imu.size());
    for (std::size_t i = 1; i < sequence.imu.size(); ++i) SSF_FUZZ_CHECK(sequence.imu[i].t_ns > sequence.imu[i - 1].t_ns);
    for (const auto& state : sequence.ground_truth) SSF_FUZZ_CHECK(state.T_W_B.matrix().allFinite());
    for (const auto& camera : sequence.cameras) {
      for (std::size_t i = 1; i < camera.frames.size(); ++i) {
        SSF_FUZZ_CHECK(camera.frames[i].t_ns > camera.frames[i - 1].t_ns);
      }
    }
  });
  return 0;
}
