// Sliding-window estimator: ms per frame (solve + marginalization) for windows of 5, 10
// and 20 frames on the feature-level simulation (tests/estimator/feature_simulation.h:
// 150 tracked features per frame, 20 Hz camera, 200 Hz IMU), one Ceres thread, started
// from ground truth. Modes: optimizer-classical (IMU + reprojection) and hybrid (IMU +
// learned relative poses, the network replaced by a noisy ground-truth replay, so network
// inference is excluded — it is reported by the learned front end's own benchmark).
// One benchmark iteration is a whole 20 s run (400 frames); the counters are per frame:
//   solve_ms, marginalization_ms: the estimator's own mean stage timings;
//   frame_ms: wall time of the run / frames (everything: preintegration, triangulation, ...);
//   cpu_frame_ms: process CPU time of the run / frames — the figure to read on a loaded
//     machine, where wall times include waiting for a core (the run is single-threaded);
//   rmse_m: position RMSE of the run against the truth.
#include <ctime>

#include <benchmark/benchmark.h>

#include "sliding_window_sim_run.h"

namespace {

using ssf::optimizer::SlidingWindowEstimator;
using ssf::optimizer::SlidingWindowMode;

const ssf::test::FeatureSimulation& simulation() {
  static const ssf::test::FeatureSimulation sim([] {
    ssf::test::FeatureSimOptions options;
    options.duration_s = 20.0;
    options.seed = 1;
    return options;
  }());
  return sim;
}

void runWindow(benchmark::State& state, SlidingWindowMode mode) {
  const auto& sim = simulation();
  const ssf::RunnerInput input = ssf::test::simulationRunnerInput(sim);
  ssf::RunnerOptions runner_options;
  runner_options.initialize_from_ground_truth = true;
  ssf::optimizer::SlidingWindowOptions options = ssf::test::slidingWindowSimulationOptions(sim, mode);
  options.window_size = static_cast<int>(state.range(0));
  options.solver.num_threads = 1;
  ssf::Vector6d variance;
  variance << Eigen::Vector3d::Constant(1e-4), Eigen::Vector3d::Constant(2.7e-5);
  double solve_ms = 0.0, marginalization_ms = 0.0, frame_ms = 0.0, cpu_frame_ms = 0.0, rmse = 0.0, features = 0.0;
  int runs = 0;
  for (auto _ : state) {
    auto source = std::make_shared<ssf::test::GroundTruthReplaySource>(sim, variance, 3);
    SlidingWindowEstimator estimator(options, mode == SlidingWindowMode::kClassical ? nullptr : source,
                                     ssf::test::simulatedFrontend(sim));
    const std::clock_t cpu_start = std::clock();
    const ssf::RunResult result = ssf::runEstimator(estimator, input, runner_options);
    const double cpu_ms = 1e3 * static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
    benchmark::DoNotOptimize(result.trajectory.data());
    solve_ms += result.diagnostics.timings_ms.at("solve");
    marginalization_ms += result.diagnostics.timings_ms.at("marginalization");
    frame_ms += 1e3 * result.wall_time_s / static_cast<double>(result.trajectory.size());
    cpu_frame_ms += cpu_ms / static_cast<double>(result.trajectory.size());
    rmse += ssf::test::trajectoryErrors(sim, result.trajectory).position_rmse_m;
    features += result.diagnostics.counters.at("mean_features_in_window");
    ++runs;
  }
  state.counters["solve_ms"] = solve_ms / runs;
  state.counters["marginalization_ms"] = marginalization_ms / runs;
  state.counters["frame_ms"] = frame_ms / runs;
  state.counters["cpu_frame_ms"] = cpu_frame_ms / runs;
  state.counters["rmse_m"] = rmse / runs;
  state.counters["features"] = features / runs;
}

void BM_SlidingWindowClassical(benchmark::State& state) { runWindow(state, SlidingWindowMode::kClassical); }
void BM_SlidingWindowHybrid(benchmark::State& state) { runWindow(state, SlidingWindowMode::kHybrid); }

BENCHMARK(BM_SlidingWindowClassical)->Arg(5)->Arg(10)->Arg(20)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_SlidingWindowHybrid)->Arg(5)->Arg(10)->Arg(20)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
