// The MSCKF with the KLT front end on rendered frames (simulator/), one thread:
//  - BM_KltMsckfRendered/W/H/F: frames per second of tracking + filter (propagation,
//    cloning, update) over 60 frames of a simulated MAV flight, rendered once before
//    timing; 752x480 with a 150-feature budget and 256x128 with the default budget.
//    frames_per_s is from CPU time; the frontend_ms / filter_ms counters split it.
//  - --monte-carlo=N [--duration=S] [--profile=mav|car|handheld]: filter consistency
//    on rendered data. N seeds, each a fresh world and flight rendered at 256x128,
//    the filter started from ground truth perturbed by a draw from its initial
//    covariance; prints the average pose NEES (6 dof) against the 95 % band of the
//    mean of N chi-square(6) variables, and the final drift. --pixel-noise overrides
//    the filter's feature noise (1 px by default); --no-fej turns first-estimate
//    Jacobians off.
//
//   ssf_msckf_rendered_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//   ssf_msckf_rendered_bench --monte-carlo=20 --duration=8 [--pixel-noise=PX] [--no-fej] [--frontend-config=YAML]
// --frontend-config takes the KLT settings of a front-end YAML (config/frontends/klt.yaml
// layout) instead of the built-in defaults, for --monte-carlo and for the timings.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include "ssf/datasets/image_view.h"
#include <Eigen/Cholesky>
#include <opencv2/core.hpp>

#include "ssf/estimator/msckf_chi_square.h"
#include "ssf/estimator/msckf_estimator.h"
#include "ssf/frontends/klt_observation_source.h"
#include "ssf/frontends/tracker_config.h"
#include "ssf/frontends/tracker_factory.h"
#include "ssf/simulator/simulation.h"

namespace {

using ssf::simulator::MotionProfile;
using ssf::simulator::Simulation;

/// MSCKF options matching the simulated sensors (as `ssf run` builds them).
ssf::MsckfEstimatorOptions msckfOptions(const ssf::Sequence& sequence) {
  const ssf::CameraCalibration& camera = sequence.cameras.front().calibration;
  ssf::MsckfEstimatorOptions o;
  o.filter.imu_noise = sequence.imu_calibration.noise;
  o.filter.T_B_C = camera.T_B_C;
  o.filter.time_offset_s = ssf::nsToSeconds(camera.time_offset_ns);
  o.filter.focal_length_px = 0.5 * (camera.intrinsics.fx + camera.intrinsics.fy);
  return o;
}

/// Ground truth at t (IMU clock), interpolated; velocity and biases from the earlier sample.
ssf::ImuState trueState(const ssf::Sequence& sequence, ssf::TimestampNs t_ns) {
  const auto& gt = sequence.ground_truth;
  auto it = std::lower_bound(gt.begin(), gt.end(), t_ns, [](const ssf::GroundTruthState& s, ssf::TimestampNs t) { return s.t_ns < t; });
  if (it == gt.end()) it = std::prev(gt.end());
  const ssf::GroundTruthState& b = *it;
  const ssf::GroundTruthState& a = it == gt.begin() ? b : *std::prev(it);
  const double alpha = b.t_ns == a.t_ns ? 0.0 : static_cast<double>(t_ns - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  const ssf::SE3 T = ssf::SE3::interpolateDecoupled(a.T_W_B, b.T_W_B, std::clamp(alpha, 0.0, 1.0));
  ssf::ImuState s;
  s.t_ns = t_ns;
  s.q_W_B = T.rotation();
  s.p_W_B = T.translation();
  if (a.v_W && b.v_W) s.v_W = (1.0 - alpha) * *a.v_W + alpha * *b.v_W;
  if (a.gyro_bias) s.gyro_bias = *a.gyro_bias;
  if (a.accel_bias) s.accel_bias = *a.accel_bias;
  return s;
}

struct RunStats {
  std::vector<double> pose_nees;
  double final_position_error_m = 0.0;
  double distance_m = 0.0;
  std::size_t failures = 0;
  double frontend_ms = 0.0, filter_ms = 0.0, features_used = 0.0;
};

/// Runs KLT + MSCKF over `frames` (pre-rendered, one per camera frame, in order) with
/// the runner's ordering: every IMU sample up to the frame and the first after it.
double g_pixel_noise_px = 0.0;  ///< --pixel-noise: overrides MsckfOptions::pixel_noise_px when > 0
bool g_no_fej = false;          ///< --no-fej: first-estimate Jacobians off
ssf::KltOptions g_klt;          ///< --frontend-config: the KLT settings (built-in defaults otherwise)

RunStats runSequence(const Simulation& sim, const std::vector<cv::Mat>& frames, const ssf::KltOptions& klt,
                     const ssf::ImuState& init, bool collect_nees) {
  const ssf::Sequence& sequence = sim.sequence();
  ssf::FeatureTrackerOptions tracker;
  tracker.klt = klt;
  auto source = std::make_shared<ssf::TrackerObservationSource>(
      ssf::makeFeatureTracker(tracker, ssf::CameraModel(sequence.cameras.front().calibration.intrinsics)));
  ssf::MsckfEstimatorOptions options = msckfOptions(sequence);
  if (g_pixel_noise_px > 0.0) options.filter.pixel_noise_px = g_pixel_noise_px;
  if (g_no_fej) options.filter.first_estimate_jacobians = false;
  ssf::MsckfEstimator msckf(options, [source](const ssf::FrameInput& f) { return (*source)(f); });
  msckf.initializeFromState(init);
  RunStats stats;
  const auto& imu = sequence.imu;
  const auto& camera_frames = sequence.cameras.front().frames;
  std::size_t next = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const ssf::TimestampNs t = camera_frames[i].t_ns;
    while (next < imu.size() && imu[next].t_ns <= t) msckf.feedImu(imu[next++]);
    if (next < imu.size()) msckf.feedImu(imu[next++]);
    ssf::FrameInput input;
    input.t_ns = t;
    input.index = i;
    input.image = ssf::imageFromMat(frames[i]);  // shares the pixels, no copy
    msckf.feedFrame(input);
    if (!collect_nees) continue;
    const ssf::MsckfState& state = msckf.filter().state();
    if (state.imu.t_ns < init.t_ns) continue;
    const ssf::ImuState truth = trueState(sequence, state.imu.t_ns);
    const ssf::ImuErrorVector e = ssf::boxMinus(truth, state.imu);
    const Eigen::Matrix<double, 6, 1> e6 = e.head<6>();
    const Eigen::Matrix<double, 6, 6> P6 = state.P.topLeftCorner<6, 6>();
    stats.pose_nees.push_back(e6.dot(P6.ldlt().solve(e6)));
    stats.final_position_error_m = e.segment<3>(ssf::ImuErrorIndex::kPosition).norm();
  }
  const ssf::EstimatorDiagnostics d = msckf.diagnostics();
  stats.failures = d.failures.size();
  stats.frontend_ms = d.timings_ms.count("frontend") ? d.timings_ms.at("frontend") : 0.0;
  stats.filter_ms = d.timings_ms.count("filter") ? d.timings_ms.at("filter") : 0.0;
  stats.features_used = d.counters.at("mean_features_used");
  const auto& gt = sequence.ground_truth;
  for (std::size_t k = 1; k < gt.size(); ++k) stats.distance_m += (gt[k].T_W_B.translation() - gt[k - 1].T_W_B.translation()).norm();
  return stats;
}

ssf::ImuState initialState(const Simulation& sim) {
  const ssf::Sequence& sequence = sim.sequence();
  const ssf::TimestampNs t0 = sequence.cameras.front().frames.front().t_ns + sequence.cameras.front().calibration.time_offset_ns;
  return trueState(sequence, std::max(t0, sequence.imu.front().t_ns));
}

struct Rendered {
  std::unique_ptr<Simulation> sim;
  std::vector<cv::Mat> frames;
};

Rendered render(MotionProfile profile, std::uint64_t seed, double duration_s, int width, int height, std::size_t max_frames) {
  ssf::simulator::SimulationConfig config = ssf::simulator::defaultSimulationConfig(profile);
  config.seed = seed;
  config.duration_s = duration_s;
  config.camera.width = width;
  config.camera.height = height;
  Rendered r;
  r.sim = std::make_unique<Simulation>(config);
  const std::size_t n = std::min(max_frames, r.sim->frameCount());
  for (std::size_t i = 0; i < n; ++i) r.frames.push_back(r.sim->renderFrame(i));
  return r;
}

void BM_KltMsckfRendered(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0));
  const int height = static_cast<int>(state.range(1));
  static std::map<int, Rendered> cache;
  Rendered& rendered = cache[width];
  if (!rendered.sim) rendered = render(MotionProfile::kMav, 7, 3.5, width, height, 60);
  ssf::KltOptions klt = g_klt;
  klt.max_features = static_cast<int>(state.range(2));
  const ssf::ImuState init = initialState(*rendered.sim);
  std::size_t frames = 0;
  RunStats last;
  for (auto _ : state) {
    last = runSequence(*rendered.sim, rendered.frames, klt, init, false);
    frames += rendered.frames.size();
  }
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
  state.counters["frontend_ms"] = last.frontend_ms;
  state.counters["filter_ms"] = last.filter_ms;
  state.counters["features_used"] = last.features_used;
}
// (width, height, feature budget)
BENCHMARK(BM_KltMsckfRendered)->Args({752, 480, 150})->Args({256, 128, 200})->Unit(benchmark::kMillisecond);

int monteCarlo(int runs, double duration_s, MotionProfile profile) {
  double nees = 0.0, drift = 0.0, worst_drift = 0.0;
  std::size_t failures = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int run = 0; run < runs; ++run) {
    const Rendered r = render(profile, 100 + static_cast<std::uint64_t>(run), duration_s, 256, 128, 1u << 30);
    const ssf::ImuState truth0 = initialState(*r.sim);
    const ssf::MsckfEstimatorOptions options = msckfOptions(r.sim->sequence());
    // Start from a draw of the initial covariance so that the NEES is meaningful: the one
    // initializeFromState gives the filter (known_state_initial_std for the IMU state).
    ssf::MsckfOptions drawn = options.filter;
    const ssf::MsckfInitialStd& known = options.filter.known_state_initial_std;
    drawn.initial_std.attitude_rad = known.attitude_rad;
    drawn.initial_std.yaw_rad = known.yaw_rad;
    drawn.initial_std.position_m = known.position_m;
    drawn.initial_std.velocity_mps = known.velocity_mps;
    drawn.initial_std.gyro_bias_radps = known.gyro_bias_radps;
    drawn.initial_std.accel_bias_mps2 = known.accel_bias_mps2;
    const ssf::MsckfState prior(truth0, drawn);
    std::mt19937_64 rng(5000 + static_cast<std::uint64_t>(run));
    std::normal_distribution<double> normal(0.0, 1.0);
    ssf::ImuErrorVector w;
    for (int i = 0; i < ssf::kImuErrorDim; ++i) w(i) = normal(rng);
    const Eigen::MatrixXd L = prior.P.topLeftCorner(ssf::kImuErrorDim, ssf::kImuErrorDim).llt().matrixL();
    const RunStats s = runSequence(*r.sim, r.frames, g_klt, ssf::boxPlus(truth0, L * w), true);
    double mean = 0.0;
    for (double n : s.pose_nees) mean += n;
    mean /= std::max<std::size_t>(1, s.pose_nees.size());
    nees += mean;
    const double d = s.final_position_error_m / std::max(1e-9, s.distance_m);
    drift += d;
    worst_drift = std::max(worst_drift, d);
    failures += s.failures;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("run %2d/%d seed %3d: mean pose NEES %6.2f, final error %.3f m over %.1f m, %zu failures, %.1f features used/frame (elapsed %.0f s, ETA %.0f s)\n",
                run + 1, runs, 100 + run, mean, s.final_position_error_m, s.distance_m, s.failures, s.features_used, elapsed,
                elapsed / (run + 1) * (runs - run - 1));
    std::fflush(stdout);
  }
  const double low = ssf::chiSquareQuantile(0.025, 6 * runs) / runs;
  const double high = ssf::chiSquareQuantile(0.975, 6 * runs) / runs;
  std::printf("rendered %s 256x128, %d runs x %.0f s: mean pose NEES %.2f (95%% band [%.2f, %.2f]), final drift mean %.3f %% worst %.3f %%, failures %zu\n",
              ssf::simulator::toString(profile).c_str(), runs, duration_s, nees / runs, low, high, 100.0 * drift / runs,
              100.0 * worst_drift, failures);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  cv::setNumThreads(1);  // one core: OpenCV's LK and pyramids would use a thread pool
  int runs = 0;
  double duration_s = 10.0;
  MotionProfile profile = MotionProfile::kMav;
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--monte-carlo=", 14) == 0) runs = std::atoi(argv[i] + 14);
    if (std::strncmp(argv[i], "--duration=", 11) == 0) duration_s = std::atof(argv[i] + 11);
    if (std::strncmp(argv[i], "--pixel-noise=", 14) == 0) g_pixel_noise_px = std::atof(argv[i] + 14);
    if (std::strcmp(argv[i], "--no-fej") == 0) g_no_fej = true;
    if (std::strncmp(argv[i], "--frontend-config=", 18) == 0) g_klt = ssf::loadFeatureTrackerOptions(argv[i] + 18).klt;
    if (std::strncmp(argv[i], "--profile=", 10) == 0) {
      const auto p = ssf::simulator::motionProfileFromString(argv[i] + 10);
      if (!p) {
        std::fprintf(stderr, "unknown profile %s\n", argv[i] + 10);
        return 1;
      }
      profile = *p;
    }
  }
  if (runs > 0) return monteCarlo(runs, duration_s, profile);
  // Google Benchmark rejects flags it does not know: pass it only its own.
  std::vector<char*> benchmark_args;
  for (int i = 0; i < argc; ++i) {
    if (i == 0 || std::strncmp(argv[i], "--frontend-config=", 18) != 0) benchmark_args.push_back(argv[i]);
  }
  argc = static_cast<int>(benchmark_args.size());
  argv = benchmark_args.data();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
