// MSCKF filter cost per frame on the feature-level simulation (tests/estimator/
// feature_simulation.h): 150 features per frame, 20 Hz camera, 200 Hz IMU, one thread.
// Each iteration runs the filter over a whole 20 s sequence; the counters give
// frames per second and milliseconds per frame (propagation + cloning + update), both
// from CPU time. Google Benchmark prints ms_per_frame with an "s" suffix (it is an
// inverted rate of kiloframes): read "1.28s" as 1.28 ms per frame.
//
//   ssf_msckf_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//   ssf_msckf_bench --monte-carlo=20      # NEES / drift figures over 20 runs, then exit
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "msckf_sim_run.h"
#include "ssf/core/chi_square.h"

namespace {

using ssf::test::FeatureSimOptions;
using ssf::test::FeatureSimulation;

const FeatureSimulation& simulation(int features) {
  static std::vector<std::unique_ptr<FeatureSimulation>> cache(1000);
  if (!cache[features]) {
    FeatureSimOptions options;
    options.duration_s = 20.0;
    options.max_features = features;
    options.seed = 42;
    cache[features] = std::make_unique<FeatureSimulation>(options);
  }
  return *cache[features];
}

void BM_MsckfSequence(benchmark::State& state) {
  const FeatureSimulation& sim = simulation(static_cast<int>(state.range(0)));
  ssf::MsckfOptions options = ssf::test::simulationFilterOptions(sim);
  options.max_clones = static_cast<int>(state.range(1));
  std::size_t frames = 0;
  for (auto _ : state) {
    ssf::MsckfFilter filter(options);
    filter.initialize(sim.trueState(0));
    std::size_t next = 0;
    for (const ssf::test::SimFrame& frame : sim.frames()) {
      while (next < sim.imu().size() && sim.imu()[next].t_ns <= frame.t_ns + 50'000'000) filter.feedImu(sim.imu()[next++]);
      benchmark::DoNotOptimize(filter.feedFrame(frame.t_ns, frame.observations, frame.missing));
    }
    frames += sim.frames().size();
  }
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
  state.counters["ms_per_frame"] =
      benchmark::Counter(static_cast<double>(frames) / 1000.0, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
// (features per frame, window size)
BENCHMARK(BM_MsckfSequence)->Args({150, 11})->Args({150, 6})->Args({50, 11})->Unit(benchmark::kMillisecond);

// Filter consistency over Monte-Carlo runs (different worlds, noise and initial errors):
// average pose NEES (6 dof) against the 95 % band of the mean of `runs` chi-square(6).
int monteCarlo(int runs, double duration_s) {
  for (const bool fej : {true, false}) {
    double nees = 0.0, worst_drift = 0.0, drift = 0.0;
    std::size_t failures = 0;
    for (int run = 0; run < runs; ++run) {
      FeatureSimOptions sim_options;
      sim_options.duration_s = duration_s;
      sim_options.seed = 1000 + run;
      const FeatureSimulation sim(sim_options);
      ssf::MsckfOptions options = ssf::test::simulationFilterOptions(sim);
      options.first_estimate_jacobians = fej;
      const ssf::test::SimRunResult result = ssf::test::runMsckfOnSimulation(sim, options, 2000 + run);
      nees += result.meanNees();
      const double d = result.final_position_error_m / result.distance_m;
      drift += d;
      worst_drift = std::max(worst_drift, d);
      failures += result.failures;
    }
    const double low = ssf::chiSquareQuantile(0.025, 6 * runs) / runs;
    const double high = ssf::chiSquareQuantile(0.975, 6 * runs) / runs;
    std::printf("FEJ %-3s runs %d x %.0f s: mean pose NEES %.2f (95%% band [%.2f, %.2f]), final drift mean %.3f %% worst %.3f %%, failures %zu\n",
                fej ? "on" : "off", runs, duration_s, nees / runs, low, high, 100.0 * drift / runs, 100.0 * worst_drift, failures);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--monte-carlo=", 14) == 0) return monteCarlo(std::atoi(argv[i] + 14), 40.0);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
