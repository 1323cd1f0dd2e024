// Rendering along real motions, one thread, default render settings (car / mav profile
// YAML values: 2x2 supersampling): ms per frame of KITTI 05 (2,761 frames; frames spread
// over the whole drive, so the estimate covers every part of the street) at the default
// 620x188 and the full 1241x376, and of EuRoC V1_02 at the default 376x240 and the full
// 752x480. items_per_second = frames/s; KITTI 05 render time = 2761 / that.
// Needs ../shared/data or $SSF_SHARED_DATA.
#include <cstdlib>
#include <filesystem>
#include <memory>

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

void BM_RenderKitti05(benchmark::State& state) {
  const fs::path poses = sharedDataDir() / "kitti_odometry_poses";
  if (!fs::exists(poses / "05.txt")) {
    state.SkipWithError("KITTI 05 poses not found");
    return;
  }
  KittiDriveOptions options;
  options.camera = ssf::readCameraSensorYaml(simulatorConfigDir() / "kitti_cam0.yaml");
  options.width = static_cast<int>(state.range(0));
  options.height = static_cast<int>(state.range(1));
  options.render = loadSimulationConfig(simulatorConfigDir() / "car.yaml").render;
  const KittiDriveSimulation simulation(readKittiPoses(poses / "05.txt", poses / "times_05.txt"), options);
  std::size_t frame = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(simulation.renderFrame(frame).data);
    frame = (frame + 97) % simulation.frameCount();
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_RenderEurocV1_02(benchmark::State& state) {
  const fs::path flight = sharedDataDir() / "euroc" / "V1_02_medium_imu_gt";
  if (!fs::exists(flight)) {
    state.SkipWithError("EuRoC V1_02 not found");
    return;
  }
  EurocFlightOptions options;
  options.camera = ssf::readCameraSensorYaml(simulatorConfigDir() / "euroc_cam0.yaml");
  options.width = static_cast<int>(state.range(0));
  options.height = static_cast<int>(state.range(1));
  options.render = loadSimulationConfig(simulatorConfigDir() / "mav.yaml").render;
  const EurocFlightSimulation simulation(flight, options);
  std::size_t frame = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(simulation.renderFrame(frame).data);
    frame = (frame + 53) % simulation.frameCount();
  }
  state.SetItemsProcessed(state.iterations());
}

BENCHMARK(BM_RenderKitti05)->Args({620, 188})->Args({1241, 376})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderEurocV1_02)->Args({376, 240})->Args({752, 480})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
