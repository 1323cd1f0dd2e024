// One KITTI oxts packet file on arbitrary bytes; what reads must convert to finite poses.
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "fuzz_support.h"
#include "ssf/datasets/kitti_raw.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = ssf::fuzz::scratchDir() / "0000000000.txt";
  ssf::fuzz::writeBytes(path, ssf::fuzz::asText(data, size));
  ssf::fuzz::expectOnlyInputError([&] {
    const ssf::OxtsPacket packet = ssf::readOxtsPacket(path);
    ssf::OxtsPacket moved = packet;
    moved.lat = packet.lat * 0.5;
    const auto poses = ssf::oxtsToPoses({packet, moved, packet});
    SSF_FUZZ_CHECK(poses.size() == 3);
    SSF_FUZZ_CHECK(poses[0].translation().norm() < 1e-6);
    for (const auto& pose : poses) SSF_FUZZ_CHECK(pose.matrix().allFinite());
  });
  return 0;
}
