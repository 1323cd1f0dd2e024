// Learned front end speed (DESIGN §7): inference ms per frame through the streaming
// API (loadLearnedFrontend -> feedFrame) at 1 and 2 torch threads, for the default and
// the paper-size config, and training throughput (frame pairs per minute) of the
// default config (forward + backward + Adam on batches of 8 subsequences x 8 pairs).
// The vo rows time the shipped recipe (default.yaml) as the vision-only variant, with its
// mirror averaging (each pair and its mirror, learned_frontend.h) and without it.
// Random weights: speed does not depend on them. Run with --benchmark_repetitions=5
// and read the medians; preload libtcmalloc_minimal.so.4 as training does.
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <torch/torch.h>

#include "checkpoint.h"
#include "network.h"
#include "ssf/learned/learned_frontend.h"

namespace {

using namespace ssf;
using namespace ssf::learned;

/// config/network/<name>.yaml; "vo" is default.yaml's recipe as the vision-only variant.
LearnedConfig configNamed(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(SSF_SOURCE_DIR) / "config" / "network";
  if (name != "vo") return loadLearnedConfig(dir / (name + ".yaml"));
  LearnedConfig config = loadLearnedConfig(dir / "default.yaml");
  config.network.fusion.variant = FusionVariant::kVisionOnly;
  return config;
}

std::filesystem::path modelFile(const std::string& name) {
  const LearnedConfig config = configNamed(name);
  // Named by the config's hash, so an edited config never reuses a stale file.
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("ssf_learned_bench_" + name + "_" + std::to_string(std::hash<std::string>{}(toYaml(config))) + ".pt");
  if (!std::filesystem::exists(path)) {
    SelectiveFusionNet net(config.network);
    saveModel(path, config, net);
  }
  return path;
}

void BM_Inference(benchmark::State& state, const std::string& name, std::optional<bool> mirror_averaging) {
  const int threads = static_cast<int>(state.range(0));
  LearnedFrontendOptions options;
  options.threads = threads;
  options.mirror_averaging = mirror_averaging;
  auto frontend = loadLearnedFrontend(modelFile(name), options);
  // A 752x480 EuRoC-size gray frame: resizing is part of the per-frame cost.
  auto pixels = std::make_shared<cv::Mat>(480, 752, CV_8UC1);
  cv::randu(*pixels, 0, 255);
  FrameInput frame;
  frame.image = {pixels->cols, pixels->rows, 1, pixels->step[0], pixels->data, pixels};
  TimestampNs t = 0;
  auto feedInterval = [&] {
    for (int i = 0; i < 10; ++i) {
      t += 5'000'000;
      ImuSample s;
      s.t_ns = t;
      s.accel.z() = 9.81;
      frontend->feedImu(s);
    }
    frame.t_ns = t;
  };
  feedInterval();
  frontend->feedFrame(frame);
  for (auto _ : state) {
    feedInterval();
    benchmark::DoNotOptimize(frontend->feedFrame(frame));
  }
  state.counters["ms_per_frame"] = benchmark::Counter(static_cast<double>(state.iterations()) * 1e-3,
                                                      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_TrainingStep(benchmark::State& state) {
  torch::set_num_threads(static_cast<int>(state.range(0)));
  const LearnedConfig config = configNamed("default");
  const NetworkConfig& n = config.network;
  const int64_t b = config.training.batch_size, l = config.training.sequence_length;
  SelectiveFusionNet net(n);
  net->train();
  torch::optim::Adam adam(net->parameters(), torch::optim::AdamOptions(1e-3));
  const torch::Tensor images =
      torch::randint(0, 256, {b, l, 2 * n.imageChannels(), n.visual.image_height, n.visual.image_width})
          .to(torch::kFloat32);
  const torch::Tensor imu = torch::randn({b, l, n.inertial.window_samples, 7});
  const torch::Tensor targets = torch::randn({b, l, 6});
  for (auto _ : state) {
    adam.zero_grad();
    const Prediction p = net->forward(images, imu, 1.0, MaskMode::kStochastic);
    const torch::Tensor loss = (p.pose - targets).pow(2).mean() + 0.1 * p.logvar.mean();
    loss.backward();
    adam.step();
  }
  state.SetItemsProcessed(state.iterations() * b * l);
  state.counters["frames_per_min"] =
      benchmark::Counter(static_cast<double>(state.iterations() * b * l) * 60.0, benchmark::Counter::kIsRate);
}

BENCHMARK_CAPTURE(BM_Inference, default, std::string("default"), std::nullopt)
    ->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Inference, paper, std::string("paper"), std::nullopt)
    ->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Inference, vo_mirror_averaged, std::string("vo"), std::nullopt)
    ->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Inference, vo_single, std::string("vo"), std::optional<bool>(false))
    ->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_TrainingStep)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
