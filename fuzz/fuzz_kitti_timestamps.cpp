// KITTI timestamps.txt on arbitrary bytes.
#include <cstdio>
#include <cstdlib>

#include "fuzz_support.h"
#include "ssf/datasets/kitti_raw.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = ssf::fuzz::scratchDir() / "timestamps.txt";
  ssf::fuzz::writeBytes(path, ssf::fuzz::asText(data, size));
  ssf::fuzz::expectOnlyInputError([&] {
    const auto stamps = ssf::readKittiTimestamps(path);
    for (const auto t_ns : stamps) {
      // 1900..2200 lies well inside int64 ns.
      SSF_FUZZ_CHECK(t_ns > -2'300'000'000'000'000'000 && t_ns < 7'300'000'000'000'000'000);
    }
  });
  return 0;
}
