// How long reading a real EuRoC flight takes: the whole V1_01_easy IMU stream (29,120
// rows) and ground truth (2,895 rows), and the same with the camera's image list.
// Run: ssf_read_bench --benchmark_repetitions=5 (reports mean, median, stddev).
// Data from $SSF_SHARED_DATA or ../shared/data; skipped with a message when absent.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include <benchmark/benchmark.h>

#include "bench_data.h"
#include "ssf/datasets/euroc.h"

namespace fs = std::filesystem;

namespace {

fs::path excerpt() {
  return ssf::bench::sharedDataDir() / "euroc" / "V1_01_easy_excerpt";
}

/// A folder holding only imu0/ and state_groundtruth_estimate0/ of the excerpt (symlinks),
/// so the benchmark measures the two CSV streams and nothing else. Removed at exit.
class ImuAndGroundTruthOnly {
 public:
  ImuAndGroundTruthOnly() : root_(fs::temp_directory_path() / ("ssf_read_bench_" + std::to_string(::getpid()))) {
    fs::create_directories(root_ / "V1_01" / "mav0");
    for (const char* stream : {"imu0", "state_groundtruth_estimate0"}) {
      fs::create_directory_symlink(fs::absolute(excerpt() / "mav0" / stream), root_ / "V1_01" / "mav0" / stream);
    }
  }
  ~ImuAndGroundTruthOnly() {
    std::error_code ignored;
    fs::remove_all(root_, ignored);
  }
  fs::path folder() const { return root_ / "V1_01"; }

 private:
  fs::path root_;
};

std::size_t bytesOf(const fs::path& mav0) {
  return static_cast<std::size_t>(fs::file_size(mav0 / "imu0" / "data.csv") +
                                  fs::file_size(mav0 / "state_groundtruth_estimate0" / "data.csv"));
}

void BM_ReadEurocImuAndGroundTruth(benchmark::State& state) {
  if (!fs::exists(excerpt())) {
    state.SkipWithError(("real data not found: " + excerpt().string() + " (set SSF_SHARED_DATA)").c_str());
    return;
  }
  static const ImuAndGroundTruthOnly data;
  const fs::path folder = data.folder();
  std::size_t rows = 0;
  for (auto _ : state) {
    const ssf::Sequence sequence = ssf::readEurocAsl(folder);
    rows = sequence.imu.size() + sequence.ground_truth.size();
    benchmark::DoNotOptimize(sequence.imu.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * rows));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytesOf(excerpt() / "mav0")));
  state.counters["rows"] = static_cast<double>(rows);
}
BENCHMARK(BM_ReadEurocImuAndGroundTruth)->Unit(benchmark::kMillisecond);

void BM_ReadEurocAslWithImageList(benchmark::State& state) {
  if (!fs::exists(excerpt())) {
    state.SkipWithError(("real data not found: " + excerpt().string() + " (set SSF_SHARED_DATA)").c_str());
    return;
  }
  for (auto _ : state) {
    const ssf::Sequence sequence = ssf::readEurocAsl(excerpt());
    benchmark::DoNotOptimize(sequence.cameras.data());
  }
}
BENCHMARK(BM_ReadEurocAslWithImageList)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
