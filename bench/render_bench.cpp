// Simulator renderer: frames per second at 256x128 and 752x480 on one thread, for each
// motion profile's world (2x2 supersampling, the default). items_per_second = frames/s.
#include <benchmark/benchmark.h>

#include "ssf/simulator/simulation.h"

namespace {

void renderFrames(benchmark::State& state, ssf::simulator::MotionProfile profile) {
  ssf::simulator::SimulationConfig config = ssf::simulator::defaultSimulationConfig(profile);
  config.duration_s = 20.0;
  config.camera.width = static_cast<int>(state.range(0));
  config.camera.height = static_cast<int>(state.range(1));
  const ssf::simulator::Simulation simulation(config);
  std::size_t frame = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(simulation.renderFrame(frame).data);
    frame = (frame + 1) % simulation.frameCount();
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_RenderCar(benchmark::State& state) { renderFrames(state, ssf::simulator::MotionProfile::kCar); }
void BM_RenderMav(benchmark::State& state) { renderFrames(state, ssf::simulator::MotionProfile::kMav); }
void BM_RenderHandheld(benchmark::State& state) { renderFrames(state, ssf::simulator::MotionProfile::kHandheld); }

BENCHMARK(BM_RenderCar)->Args({256, 128})->Args({752, 480})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderMav)->Args({256, 128})->Args({752, 480})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderHandheld)->Args({256, 128})->Args({752, 480})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
