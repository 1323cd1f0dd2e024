// Threaded rendering (RenderOptions::threads, `ssf simulate --threads N`): ms per frame of
// KITTI 05 at the default 620x188 (car profile render settings, 2x2 supersampling) with
// 1, 2 and all threads. Wall time per frame (real_time) and CPU time of the whole process
// per frame (cpu, all threads: MeasureProcessCPUTime), so the thread overhead shows even
// on a busy machine. Every run renders the same 29 frames, spread over the whole drive
// (every 97th, like real_motion_bench.cpp), so the thread counts are compared on identical
// work; KITTI 05 render time = 2761 x the real time per frame.
// The images are byte-identical for any thread count (tests/simulator/parallel_render_test.cpp).
// Needs ../shared/data or $SSF_SHARED_DATA.
#include <cstdlib>
#include <filesystem>

#include <benchmark/benchmark.h>

#include "bench_data.h"
#include "ssf/datasets/sensor_yaml.h"
#include "ssf/simulator/real_motion.h"
#include "ssf/simulator/simulation_config.h"

namespace {

namespace fs = std::filesystem;
using namespace ssf::simulator;

using ssf::bench::sharedDataDir;
using ssf::bench::simulatorConfigDir;

void BM_RenderKitti05Threads(benchmark::State& state) {
  const fs::path poses = sharedDataDir() / "kitti_odometry_poses";
  if (!fs::exists(poses / "05.txt")) {
    state.SkipWithError("KITTI 05 poses not found");
    return;
  }
  KittiDriveOptions options;
  options.camera = ssf::readCameraSensorYaml(simulatorConfigDir() / "kitti_cam0.yaml");
  options.render = loadSimulationConfig(simulatorConfigDir() / "car.yaml").render;  // 620x188 default size
  options.render.threads = static_cast<int>(state.range(0));
  const KittiDriveSimulation simulation(readKittiPoses(poses / "05.txt", poses / "times_05.txt"), options);
  std::size_t frame = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(simulation.renderFrame(frame).data);
    frame = (frame + 97) % simulation.frameCount();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["threads"] = effectiveRenderThreads(options.render.threads);
}

BENCHMARK(BM_RenderKitti05Threads)
    ->Arg(1)
    ->Arg(2)
    ->Arg(0)
    ->Iterations(29)  // frames 0, 97, ..., 2716
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
