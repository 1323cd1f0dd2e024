// Exact optical-flow ground truth (simulator/flow_ground_truth.h) per frame pair at
// 256x128, one thread, in each profile's world:
//   BM_FlowFromDepth*  the projection + occlusion test alone, both depth maps given;
//   BM_FlowPerFrame*   what writeFlowSequence pays per pair (one new depth render + flow,
//                      the previous frame's depth reused), without the file writes.
// items_per_second = frame pairs per second.
#include <benchmark/benchmark.h>

#include "ssf/simulator/flow_ground_truth.h"
#include "ssf/simulator/simulation.h"

namespace {

using ssf::simulator::MotionProfile;

ssf::simulator::SimulationConfig config256x128(MotionProfile profile) {
  ssf::simulator::SimulationConfig config = ssf::simulator::defaultSimulationConfig(profile);
  config.duration_s = 10.0;
  config.camera.width = 256;
  config.camera.height = 128;
  return config;
}

void flowFromDepth(benchmark::State& state, MotionProfile profile) {
  const ssf::simulator::Simulation simulation(config256x128(profile));
  const std::size_t frames = simulation.frameCount();
  std::vector<cv::Mat> depths;
  for (std::size_t i = 0; i < frames; ++i) depths.push_back(simulation.renderer().renderDepth(simulation.cameraPose(i)));
  std::size_t i = 0;
  for (auto _ : state) {
    const auto field = ssf::simulator::computeFlow(simulation.camera(), depths[i], simulation.cameraPose(i),
                                                   simulation.cameraPose(i + 1), depths[i + 1]);
    benchmark::DoNotOptimize(field.flow.data);
    i = (i + 1) % (frames - 1);
  }
  state.SetItemsProcessed(state.iterations());
}

void flowPerFrame(benchmark::State& state, MotionProfile profile) {
  const ssf::simulator::Simulation simulation(config256x128(profile));
  const std::size_t frames = simulation.frameCount();
  std::size_t i = 0;
  cv::Mat depth_prev = simulation.renderer().renderDepth(simulation.cameraPose(0));
  for (auto _ : state) {
    cv::Mat depth_curr = simulation.renderer().renderDepth(simulation.cameraPose(i + 1));
    const auto field = ssf::simulator::computeFlow(simulation.camera(), depth_prev, simulation.cameraPose(i),
                                                   simulation.cameraPose(i + 1), depth_curr);
    benchmark::DoNotOptimize(field.flow.data);
    i = (i + 1) % (frames - 1);
    depth_prev = i == 0 ? simulation.renderer().renderDepth(simulation.cameraPose(0)) : depth_curr;
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_FlowFromDepthCar(benchmark::State& s) { flowFromDepth(s, MotionProfile::kCar); }
void BM_FlowFromDepthMav(benchmark::State& s) { flowFromDepth(s, MotionProfile::kMav); }
void BM_FlowPerFrameCar(benchmark::State& s) { flowPerFrame(s, MotionProfile::kCar); }
void BM_FlowPerFrameMav(benchmark::State& s) { flowPerFrame(s, MotionProfile::kMav); }
void BM_FlowPerFrameHandheld(benchmark::State& s) { flowPerFrame(s, MotionProfile::kHandheld); }

BENCHMARK(BM_FlowFromDepthCar)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FlowFromDepthMav)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FlowPerFrameCar)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FlowPerFrameMav)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FlowPerFrameHandheld)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
