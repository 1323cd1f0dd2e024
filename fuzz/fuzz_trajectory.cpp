// Trajectory readers (TUM, KITTI with and without times, EuRoC CSV, detection) on
// arbitrary bytes. Whatever reads must also write and read back to the same times.
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "fuzz_support.h"
#include "ssf/datasets/trajectory.h"

namespace {

using ssf::TrajectoryFormat;

void checkRoundTrip(const ssf::Trajectory& read, TrajectoryFormat format) {
  const auto dir = ssf::fuzz::scratchDir();
  const auto path = dir / "round_trip.txt";
  const auto times = dir / "round_trip_times.txt";
  ssf::writeTrajectory(read, path, format, times);
  const ssf::Trajectory again =
      ssf::readTrajectory(path, format, format == TrajectoryFormat::kKitti ? std::optional(times) : std::nullopt);
  SSF_FUZZ_CHECK(again.size() == read.size());
  for (std::size_t i = 0; i < read.size(); ++i) {
    SSF_FUZZ_CHECK(again[i].t_ns == read[i].t_ns);
    SSF_FUZZ_CHECK(again[i].T_W_B.translation() == read[i].T_W_B.translation());
    SSF_FUZZ_CHECK(std::abs(std::abs(again[i].T_W_B.rotation().dot(read[i].T_W_B.rotation())) - 1.0) < 1e-9);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  // First byte: 't' TUM, 'k' KITTI, 'e' EuRoC CSV, 'K' KITTI with times, else detection.
  const char mode = static_cast<char>(data[0]);
  std::string_view text = ssf::fuzz::asText(data + 1, size - 1);
  // KITTI with times: the bytes after the first NUL are the times file.
  std::string_view times_text;
  if (const auto nul = text.find('\0'); nul != std::string_view::npos) {
    times_text = text.substr(nul + 1);
    text = text.substr(0, nul);
  }
  const auto dir = ssf::fuzz::scratchDir();
  const auto path = dir / (mode == 'e' ? "input.csv" : "input.txt");
  const auto times = dir / "input_times.txt";
  ssf::fuzz::writeBytes(path, text);
  ssf::fuzz::writeBytes(times, times_text);
  ssf::fuzz::expectOnlyInputError([&] {
    switch (mode) {
      case 't': checkRoundTrip(ssf::readTrajectory(path, TrajectoryFormat::kTum), TrajectoryFormat::kTum); break;
      case 'k': checkRoundTrip(ssf::readTrajectory(path, TrajectoryFormat::kKitti), TrajectoryFormat::kKitti); break;
      case 'e': checkRoundTrip(ssf::readTrajectory(path, TrajectoryFormat::kEurocCsv), TrajectoryFormat::kEurocCsv); break;
      case 'K':
        checkRoundTrip(ssf::readTrajectory(path, TrajectoryFormat::kKitti, times), TrajectoryFormat::kKitti);
        break;
      default: {
        const TrajectoryFormat format = ssf::detectTrajectoryFormat(path);
        (void)ssf::readTrajectory(path, format);
      }
    }
  });
  // The time text parser on its own, against its printer.
  if (const auto t_ns = ssf::parseSecondsAsNs(text)) {
    SSF_FUZZ_CHECK(ssf::parseSecondsAsNs(ssf::formatNsAsSeconds(*t_ns)) == t_ns);
  }
  return 0;
}
