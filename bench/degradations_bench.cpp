// Cost of the degradations applied on the fly: ms per 752x480 frame (EuRoC size) for
// the image kinds, and the whole-stream IMU pass. Synthetic inputs; no data needed.
#include <benchmark/benchmark.h>

#include "ssf/degradations/degradation_plan.h"
#include "ssf/degradations/image_degradations.h"
#include "ssf/degradations/imu_degradations.h"

namespace {

cv::Mat texture(int width, int height) {
  cv::Mat image(height, width, CV_8UC1);
  ssf::CounterRng rng{1};
  for (int r = 0; r < height; ++r) {
    for (int c = 0; c < width; ++c) image.at<std::uint8_t>(r, c) = static_cast<std::uint8_t>(rng.below(256));
  }
  return image;
}

ssf::FrameLabel firstLabelWith(ssf::DegradationKind kind, const ssf::DegradationConfig& config, int w, int h) {
  ssf::PlanInput in;
  for (int k = 0; k < 20; ++k) in.frame_times_ns.push_back(k * 50'000'000LL);
  in.image_width = w;
  in.image_height = h;
  for (const auto& label : ssf::planDegradations(in, config)) {
    if (label.has(kind)) return label;
  }
  return {};
}

void imageKind(benchmark::State& state, ssf::DegradationKind kind) {
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1));
  ssf::DegradationConfig config;
  config.occlusion.event.probability = kind == ssf::DegradationKind::kOcclusion ? 1.0 : 0.0;
  config.blur_noise.event.probability = kind == ssf::DegradationKind::kBlurNoise ? 1.0 : 0.0;
  const ssf::FrameLabel label = firstLabelWith(kind, config, w, h);
  const cv::Mat clean = texture(w, h);
  for (auto _ : state) benchmark::DoNotOptimize(ssf::degradeImage(clean, label, 0, 0, w, h).data);
}

void BM_Occlusion(benchmark::State& state) { imageKind(state, ssf::DegradationKind::kOcclusion); }
void BM_BlurNoise(benchmark::State& state) { imageKind(state, ssf::DegradationKind::kBlurNoise); }
BENCHMARK(BM_Occlusion)->Args({752, 480})->Args({512, 256})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BlurNoise)->Args({752, 480})->Args({512, 256})->Unit(benchmark::kMillisecond);

// preset "all" over 145 s of 200 Hz IMU with 20 Hz frames (a whole EuRoC flight).
void BM_ImuStreamPresetAll(benchmark::State& state) {
  std::vector<ssf::ImuSample> imu;
  for (std::int64_t t = 0; t <= 145'000'000'000LL; t += 5'000'000) {
    ssf::ImuSample s;
    s.t_ns = t;
    s.gyro = Eigen::Vector3d(std::sin(1e-9 * t), 0.1, 0.2);
    s.accel = Eigen::Vector3d(0.1, std::cos(1e-9 * t), 9.81);
    imu.push_back(s);
  }
  ssf::PlanInput in;
  for (std::int64_t t = 10'000'000; t < 145'000'000'000LL; t += 50'000'000) in.frame_times_ns.push_back(t);
  in.image_width = 752;
  in.image_height = 480;
  const auto labels = ssf::planDegradations(in, ssf::degradationPreset("all"));
  for (auto _ : state) benchmark::DoNotOptimize(ssf::degradeImuStream(imu, in.frame_times_ns, labels, 0).data());
  state.counters["samples"] = static_cast<double>(imu.size());
}
BENCHMARK(BM_ImuStreamPresetAll)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
