// KLT tracking time per frame on real EuRoC frames (V1_01_easy excerpt), one thread.
//  - Still752:   the 752x480 frames as recorded (the platform stands still: LK + checks,
//                little refill), 150 features.
//  - Moving752:  the same frames shifted along a circle of 25 px radius, 4 px per frame,
//                so tracks leave the image and cells are refilled every frame.
//  - Still256x128 / Moving256x128: the frames downscaled to 256x128 (network input size).
//  - Detect752:  a tracker reset before every frame: pyramid + full detection only.
//  - *Gftt:      the same with Shi-Tomasi corners instead of FAST (the default).
//  - Stage*:     the steps of one 752x480 frame alone (150 features), to see where the
//                time goes: pyramid, forward LK, backward check, RANSAC, full detection.
// Run: ssf_klt_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// Data from $SSF_SHARED_DATA or ../shared/data; skipped with a message when absent.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "bench_data.h"
#include "ssf/datasets/euroc.h"
#include "ssf/frontends/epipolar_ransac.h"
#include "ssf/frontends/grid_detector.h"
#include "ssf/frontends/klt_tracker.h"
#include "ssf/frontends/pyramidal_flow.h"

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kFrames = 40;
constexpr ssf::TimestampNs kPeriodNs = 50'000'000;

struct Clip {
  ssf::CameraIntrinsics intrinsics;
  std::vector<cv::Mat> frames;
  std::string error;  ///< non-empty when the data could not be read
};

fs::path excerpt() {
  return ssf::bench::sharedDataDir() / "euroc" / "V1_01_easy_excerpt";
}

const Clip& stillClip() {
  static const Clip clip = [] {
    Clip c;
    try {
      const ssf::Sequence sequence = ssf::readEurocAsl(excerpt());
      const ssf::CameraStream& camera = sequence.cameras.at(0);
      c.intrinsics = camera.calibration.intrinsics;
      for (std::size_t i = 0; i < kFrames && i < camera.frames.size(); ++i) c.frames.push_back(camera.loadImage(i));
    } catch (const std::exception& e) {
      c.error = std::string("EuRoC excerpt not readable: ") + e.what();
    }
    return c;
  }();
  return clip;
}

// Frame k shifted by a point on a circle (radius 25 px, 4 px of arc per frame).
Clip movingClip(const Clip& still) {
  Clip c = still;
  for (std::size_t k = 0; k < c.frames.size(); ++k) {
    const double angle = 4.0 / 25.0 * static_cast<double>(k);
    const cv::Mat M = (cv::Mat_<double>(2, 3) << 1, 0, 25.0 * std::cos(angle), 0, 1, 25.0 * std::sin(angle));
    cv::warpAffine(still.frames[k], c.frames[k], M, still.frames[k].size(), cv::INTER_LINEAR, cv::BORDER_REFLECT_101);
  }
  return c;
}

Clip downscaled(const Clip& full, int width, int height) {
  Clip c;
  c.error = full.error;
  if (!c.error.empty()) return c;
  c.intrinsics = full.intrinsics.scaled(width, height);
  for (const cv::Mat& f : full.frames) {
    cv::Mat small;
    cv::resize(f, small, cv::Size(width, height), 0, 0, cv::INTER_AREA);
    c.frames.push_back(small);
  }
  return c;
}

ssf::KltOptions options752() {
  ssf::KltOptions o;
  o.max_features = 150;
  return o;
}

// Pixel sizes scaled with the image (256x128 is about a third of 752x480).
ssf::KltOptions options256() {
  ssf::KltOptions o;
  o.max_features = 150;
  o.cell_size_px = 16;
  o.min_distance_px = 6.0;
  o.border_px = 6;  // above lk_window_px / 2
  o.lk_window_px = 11;
  o.lk_pyramid_levels = 2;
  return o;
}

void trackClip(benchmark::State& state, const Clip& clip, const ssf::KltOptions& options, bool reset_each_frame) {
  if (!clip.error.empty() || clip.frames.empty()) {
    state.SkipWithError(clip.error.empty() ? "no frames" : clip.error.c_str());
    return;
  }
  ssf::KltTracker tracker(options, ssf::CameraModel(clip.intrinsics));
  ssf::TimestampNs t_ns = 0;
  std::size_t k = 0;
  tracker.track(t_ns, clip.frames[k]);
  double features = 0.0, detected = 0.0;
  for (auto _ : state) {
    k = (k + 1) % clip.frames.size();
    t_ns += kPeriodNs;
    if (reset_each_frame) tracker.reset();
    const ssf::TrackedFrame frame = tracker.track(t_ns, clip.frames[k]);
    features += static_cast<double>(frame.features.size());
    detected += frame.stats.detected;
    benchmark::DoNotOptimize(frame.features.data());
  }
  state.counters["features"] = benchmark::Counter(features, benchmark::Counter::kAvgIterations);
  state.counters["detected"] = benchmark::Counter(detected, benchmark::Counter::kAvgIterations);
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_KltStill752(benchmark::State& state) { trackClip(state, stillClip(), options752(), false); }
void BM_KltMoving752(benchmark::State& state) {
  static const Clip clip = movingClip(stillClip());
  trackClip(state, clip, options752(), false);
}
void BM_KltDetect752(benchmark::State& state) { trackClip(state, stillClip(), options752(), true); }
void BM_KltDetect752Gftt(benchmark::State& state) {
  ssf::KltOptions options = options752();
  options.detector = ssf::CornerDetector::kGftt;
  trackClip(state, stillClip(), options, true);
}
void BM_KltMoving752Gftt(benchmark::State& state) {
  static const Clip clip = movingClip(stillClip());
  ssf::KltOptions options = options752();
  options.detector = ssf::CornerDetector::kGftt;
  trackClip(state, clip, options, false);
}
void BM_KltStill256x128(benchmark::State& state) {
  static const Clip clip = downscaled(stillClip(), 256, 128);
  trackClip(state, clip, options256(), false);
}
void BM_KltMoving256x128(benchmark::State& state) {
  static const Clip clip = downscaled(movingClip(stillClip()), 256, 128);
  trackClip(state, clip, options256(), false);
}

// Two consecutive frames, their pyramids and 150 corners of the first, for the stage timings.
struct StageInput {
  cv::Mat frame0, frame1;
  ssf::FlowPyramid pyramid0, pyramid1;
  std::vector<cv::Point2f> corners;
  ssf::FlowResult forward;
  std::vector<Eigen::Vector2d> xn0, xn1;
};

const StageInput* stageInput(benchmark::State& state) {
  static const StageInput input = [] {
    StageInput in;
    const Clip& clip = stillClip();
    if (clip.frames.size() < 2) return in;
    const ssf::KltOptions options = options752();
    const ssf::CameraModel camera(clip.intrinsics);
    in.frame0 = clip.frames[0];
    in.frame1 = clip.frames[1];
    in.pyramid0 = ssf::buildFlowPyramid(in.frame0, options);
    in.pyramid1 = ssf::buildFlowPyramid(in.frame1, options);
    in.corners = ssf::detectGridCorners(in.frame0, {}, options.max_features, options);
    in.forward = ssf::trackPyramidalLk(in.pyramid0, in.pyramid1, in.corners, options);
    for (std::size_t i = 0; i < in.corners.size(); ++i) {
      in.xn0.push_back(camera.unproject({in.corners[i].x, in.corners[i].y}).head<2>());
      in.xn1.push_back(camera.unproject({in.forward.points[i].x, in.forward.points[i].y}).head<2>());
    }
    return in;
  }();
  if (input.corners.empty()) {
    state.SkipWithError(stillClip().error.empty() ? "no frames" : stillClip().error.c_str());
    return nullptr;
  }
  return &input;
}

void BM_StagePyramid752(benchmark::State& state) {
  const StageInput* in = stageInput(state);
  if (in == nullptr) return;
  for (auto _ : state) benchmark::DoNotOptimize(ssf::buildFlowPyramid(in->frame1, options752()).data());
}
void BM_StageForwardLk752(benchmark::State& state) {
  const StageInput* in = stageInput(state);
  if (in == nullptr) return;
  for (auto _ : state) {
    benchmark::DoNotOptimize(ssf::trackPyramidalLk(in->pyramid0, in->pyramid1, in->corners, options752()).ok.data());
  }
}
void BM_StageBackwardCheck752(benchmark::State& state) {
  const StageInput* in = stageInput(state);
  if (in == nullptr) return;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        ssf::forwardBackwardErrors(in->pyramid0, in->pyramid1, in->corners, in->forward.points, options752()).data());
  }
}
void BM_StageRansac752(benchmark::State& state) {
  const StageInput* in = stageInput(state);
  if (in == nullptr) return;
  ssf::EpipolarRansacOptions options;
  options.focal_px = 458.0;
  for (auto _ : state) benchmark::DoNotOptimize(ssf::epipolarInliers(in->xn0, in->xn1, options).data());
}
void BM_StageDetect752(benchmark::State& state) {
  const StageInput* in = stageInput(state);
  if (in == nullptr) return;
  for (auto _ : state) {
    benchmark::DoNotOptimize(ssf::detectGridCorners(in->frame0, {}, 150, options752()).data());
  }
}

BENCHMARK(BM_StagePyramid752)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StageForwardLk752)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StageBackwardCheck752)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StageRansac752)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StageDetect752)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_KltStill752)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_KltMoving752)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_KltDetect752)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_KltDetect752Gftt)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_KltMoving752Gftt)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_KltStill256x128)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_KltMoving256x128)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  cv::setNumThreads(1);  // the figure is for one core
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
