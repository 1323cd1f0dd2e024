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
//    the filter's feature noise (MsckfOptions::pixel_noise_px by default); --no-fej
//    turns first-estimate Jacobians off. Also printed: the NEES per component
//    (attitude, position) and by second, the start draws' own NEES, the accepted
//    features' NIS/dof, and the front end's real feature noise: KLT's tracks
//    triangulated with the TRUE poses, whose residual is pure measurement error.
//    --ideal-features=PX replays KLT's own tracks (ids, frames, lengths) at their true
//    projections plus N(0, PX^2) and gives the filter PX: features that match the
//    filter's model, which separates the filter's consistency from the front end's.
//    --draw-seed=N moves the start-error draws (default 5000).
//    Measured (20 runs x 8 s, MAV): KLT at 0.7 px NEES 4.18 (attitude 2.62, position
//    1.61; NIS/dof 0.018) while the measured KLT noise is 0.090 px RMS (per window
//    median 0.043, p90 0.147): the filter is pessimistic because its pixel noise is
//    ~8x the real one. At the measured 0.09 px: NEES 7.90 (2.99, 4.57): slightly
//    optimistic, the errors being heavy-tailed and correlated along a track (the gate
//    rejects 15 % of the dof). Ideal features at 0.7 px: NEES 6.08 (2.78, 3.32), NIS/dof
//    0.966, all inside their bands: the filter itself is consistent.
//
//   ssf_msckf_rendered_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//   ssf_msckf_rendered_bench --monte-carlo=20 --duration=8 [--pixel-noise=PX] [--ideal-features=PX] [--no-fej] [--frontend-config=YAML]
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

#include "ssf/core/chi_square.h"
#include "ssf/estimator/msckf_estimator.h"
#include "ssf/estimator/msckf_update.h"
#include "ssf/estimator/triangulation.h"
#include "ssf/frontends/klt_observation_source.h"
#include "ssf/frontends/tracker_config.h"
#include "ssf/frontends/tracker_factory.h"
#include "ssf/estimator/msckf_config.h"
#include "ssf/pipeline/ground_truth_state.h"
#include "ssf/pipeline/sequence_input.h"
#include "ssf/simulator/simulation.h"

namespace {

using ssf::simulator::MotionProfile;
using ssf::simulator::Simulation;

/// MSCKF options matching the simulated sensors (as `ssf run` builds them).
ssf::MsckfEstimatorOptions msckfOptions(const ssf::Sequence& sequence) {
  return ssf::msckfOptionsFor(ssf::rigCalibration(sequence));
}

/// Ground truth at t (IMU clock), clamped to the ground truth's span.
ssf::ImuState trueState(const ssf::Sequence& sequence, ssf::TimestampNs t_ns) {
  const auto& gt = sequence.ground_truth;
  ssf::ImuState s = *ssf::groundTruthStateAt(gt, std::clamp(t_ns, gt.front().t_ns, gt.back().t_ns));
  s.t_ns = t_ns;
  return s;
}

struct RunStats {
  std::vector<double> pose_nees;
  std::vector<double> attitude_nees, position_nees;  ///< the 3-dof parts of pose_nees
  double nis_per_dof = 0.0;  ///< accepted features' NIS per degree of freedom (diagnostics)
  std::map<std::uint64_t, std::vector<std::pair<std::size_t, Eigen::Vector2d>>> tracks;  ///< id -> (frame, xy) seen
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

std::uint64_t g_draw_seed = 5000;  ///< --draw-seed: run k draws its start error with seed draw_seed + k
double g_ideal_features_px = 0.0;  ///< --ideal-features: replay KLT's tracks at their true projections + this Gaussian noise

RunStats runSequence(const Simulation& sim, const std::vector<cv::Mat>& frames, const ssf::KltOptions& klt,
                     const ssf::ImuState& init, bool collect_nees,
                     const std::vector<ssf::FrameObservations>* replay = nullptr) {
  const ssf::Sequence& sequence = sim.sequence();
  ssf::FeatureTrackerOptions tracker;
  tracker.klt = klt;
  auto source = std::make_shared<ssf::TrackerObservationSource>(
      ssf::makeFeatureTracker(tracker, ssf::CameraModel(sequence.cameras.front().calibration.intrinsics)));
  ssf::MsckfEstimatorOptions options = msckfOptions(sequence);
  if (g_pixel_noise_px > 0.0) options.filter.pixel_noise_px = g_pixel_noise_px;
  if (g_no_fej) options.filter.first_estimate_jacobians = false;
  RunStats stats;
  ssf::MsckfEstimator msckf(options, [source, &stats, collect_nees, replay](const ssf::FrameInput& f) {
    ssf::FrameObservations observations = replay ? (*replay)[f.index] : (*source)(f);
    if (collect_nees) {
      for (const ssf::FeatureObservation& o : observations) stats.tracks[o.id].emplace_back(f.index, o.xy);
    }
    return observations;
  });
  msckf.initializeFromState(init);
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
    const Eigen::Vector3d e_theta = e6.head<3>(), e_p = e6.tail<3>();
    stats.attitude_nees.push_back(e_theta.dot(P6.topLeftCorner<3, 3>().ldlt().solve(e_theta)));
    stats.position_nees.push_back(e_p.dot(P6.bottomRightCorner<3, 3>().ldlt().solve(e_p)));
    stats.final_position_error_m = e.segment<3>(ssf::ImuErrorIndex::kPosition).norm();
  }
  const ssf::EstimatorDiagnostics d = msckf.diagnostics();
  stats.failures = d.failures.size();
  stats.frontend_ms = d.timings_ms.count("frontend") ? d.timings_ms.at("frontend") : 0.0;
  stats.filter_ms = d.timings_ms.count("filter") ? d.timings_ms.at("filter") : 0.0;
  stats.features_used = d.counters.at("mean_features_used");
  stats.nis_per_dof = d.counters.count("nis_per_dof") ? d.counters.at("nis_per_dof") : 0.0;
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

double mean(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x;
  return sum / static_cast<double>(std::max<std::size_t>(1, v.size()));
}

/// The feature noise the filter actually sees: each track, cut into windows of at most
/// `window` observations (the filter's clone window), is triangulated with the TRUE
/// camera poses; with exact poses the residual r of n views is pure measurement error and
/// |r|^2 / sigma^2 ~ chi-square(2n - 3), so sum|r|^2 / sum(2n - 3) estimates sigma^2 after
/// the 3 dof the point absorbs (what the MSCKF's nullspace projection leaves).
struct FeatureNoise {
  double sum_r2 = 0.0, sum_dof = 0.0;            ///< all windows [normalized^2], [-]
  double inlier_r2 = 0.0, inlier_dof = 0.0;      ///< windows passing a 95 % gate at the filter's sigma
  std::vector<double> window_sigma;              ///< per window sqrt(|r|^2 / (2n - 3)) [normalized]
};

void measureFeatureNoise(const Simulation& sim, const RunStats& run, int window, double filter_sigma, FeatureNoise* out) {
  ssf::ChiSquareGate gate(0.95);
  for (const auto& [id, obs] : run.tracks) {
    for (std::size_t begin = 0; begin + 3 <= obs.size(); begin += static_cast<std::size_t>(window)) {
      const std::size_t end = std::min(obs.size(), begin + static_cast<std::size_t>(window));
      std::vector<ssf::CameraObservation> views;
      for (std::size_t k = begin; k < end; ++k) views.push_back({sim.cameraPose(obs[k].first), obs[k].second});
      if (views.size() < 3) continue;
      const ssf::TriangulationResult point = ssf::triangulate(views);
      if (!point.ok()) continue;
      double r2 = 0.0;
      bool visible = true;
      for (const ssf::CameraObservation& v : views) {
        const Eigen::Vector3d p_C = v.T_W_C.inverse() * point.p_W;
        if (!(p_C.z() > 0.0)) visible = false;
        r2 += (v.xy - p_C.head<2>() / p_C.z()).squaredNorm();
      }
      if (!visible) continue;
      const int dof = 2 * static_cast<int>(views.size()) - 3;
      out->sum_r2 += r2;
      out->sum_dof += dof;
      if (r2 / (filter_sigma * filter_sigma) < gate.threshold(dof)) {
        out->inlier_r2 += r2;
        out->inlier_dof += dof;
      }
      out->window_sigma.push_back(std::sqrt(r2 / dof));
    }
  }
}

/// KLT's tracks (same ids, frames and lengths) moved to the true projections of the point
/// each track triangulates to with the true camera poses, plus N(0, sigma_px^2) per axis:
/// a front end whose error is exactly what the filter assumes. Untriangulable tracks are dropped.
std::vector<ssf::FrameObservations> idealObservations(const Simulation& sim, const RunStats& run, std::size_t frames,
                                                      double sigma_normalized, std::uint64_t seed) {
  std::vector<ssf::FrameObservations> out(frames);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, sigma_normalized);
  for (const auto& [id, obs] : run.tracks) {
    if (obs.size() < 2) continue;
    std::vector<ssf::CameraObservation> views;
    for (const auto& [frame, xy] : obs) views.push_back({sim.cameraPose(frame), xy});
    const ssf::TriangulationResult point = ssf::triangulate(views);
    if (!point.ok()) continue;
    for (const auto& [frame, xy] : obs) {
      const Eigen::Vector3d p_C = sim.cameraPose(frame).inverse() * point.p_W;
      if (!(p_C.z() > 0.0)) continue;
      ssf::FeatureObservation o;
      o.id = id;
      o.xy = p_C.head<2>() / p_C.z() + Eigen::Vector2d(normal(rng), normal(rng));
      out[frame].push_back(o);
    }
  }
  return out;
}

int monteCarlo(int runs, double duration_s, MotionProfile profile) {
  double nees = 0.0, drift = 0.0, worst_drift = 0.0;
  double attitude_nees = 0.0, position_nees = 0.0, nis = 0.0;
  double start_nees = 0.0, start_attitude = 0.0;  ///< of the drawn start errors (summed over runs)
  FeatureNoise noise;
  double focal_px = 0.0, filter_sigma_px = 0.0;
  // NEES by time since the start, one bin per second (attitude, position; summed over runs).
  std::vector<double> bin_attitude, bin_position, bin_count;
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
    std::mt19937_64 rng(g_draw_seed + static_cast<std::uint64_t>(run));
    std::normal_distribution<double> normal(0.0, 1.0);
    ssf::ImuErrorVector w;
    for (int i = 0; i < ssf::kImuErrorDim; ++i) w(i) = normal(rng);
    const Eigen::MatrixXd L = prior.P.topLeftCorner(ssf::kImuErrorDim, ssf::kImuErrorDim).llt().matrixL();
    // The start error's own pose NEES is |w_pose|^2 (L is lower triangular): a chi-square(6)
    // draw that the unobservable yaw and position carry through the whole run.
    start_nees += w.head<6>().squaredNorm();
    start_attitude += w.head<3>().squaredNorm();
    RunStats s = runSequence(*r.sim, r.frames, g_klt, ssf::boxPlus(truth0, L * w), true);
    if (g_ideal_features_px > 0.0) {
      const double f = options.filter.focal_length_px;
      const std::vector<ssf::FrameObservations> ideal =
          idealObservations(*r.sim, s, r.frames.size(), g_ideal_features_px / f, 9000 + static_cast<std::uint64_t>(run));
      s = runSequence(*r.sim, r.frames, g_klt, ssf::boxPlus(truth0, L * w), true, &ideal);
    }
    const double run_nees = mean(s.pose_nees);
    nees += run_nees;
    attitude_nees += mean(s.attitude_nees);
    position_nees += mean(s.position_nees);
    nis += s.nis_per_dof;
    const double frame_rate = r.sim->config().camera.rate_hz;
    for (std::size_t k = 0; k < s.attitude_nees.size(); ++k) {
      const std::size_t bin = static_cast<std::size_t>(static_cast<double>(k) / frame_rate);
      if (bin >= bin_count.size()) bin_attitude.resize(bin + 1), bin_position.resize(bin + 1), bin_count.resize(bin + 1);
      bin_attitude[bin] += s.attitude_nees[k];
      bin_position[bin] += s.position_nees[k];
      bin_count[bin] += 1.0;
    }
    ssf::MsckfOptions effective = options.filter;
    if (g_pixel_noise_px > 0.0) effective.pixel_noise_px = g_pixel_noise_px;
    focal_px = effective.focal_length_px;
    filter_sigma_px = effective.pixel_noise_px;
    measureFeatureNoise(*r.sim, s, effective.max_clones, effective.normalizedNoise(), &noise);
    const double d = s.final_position_error_m / std::max(1e-9, s.distance_m);
    drift += d;
    worst_drift = std::max(worst_drift, d);
    failures += s.failures;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("run %2d/%d seed %3d: mean pose NEES %6.2f (attitude %.2f, position %.2f), NIS/dof %.2f, final error %.3f m over %.1f m, %zu failures, %.1f features used/frame (elapsed %.0f s, ETA %.0f s)\n",
                run + 1, runs, 100 + run, run_nees, mean(s.attitude_nees), mean(s.position_nees), s.nis_per_dof, s.final_position_error_m, s.distance_m, s.failures, s.features_used, elapsed,
                elapsed / (run + 1) * (runs - run - 1));
    std::fflush(stdout);
  }
  const double low = ssf::chiSquareQuantile(0.025, 6 * runs) / runs;
  const double high = ssf::chiSquareQuantile(0.975, 6 * runs) / runs;
  std::printf("rendered %s 256x128, %d runs x %.0f s: mean pose NEES %.2f (95%% band [%.2f, %.2f]), final drift mean %.3f %% worst %.3f %%, failures %zu\n",
              ssf::simulator::toString(profile).c_str(), runs, duration_s, nees / runs, low, high, 100.0 * drift / runs,
              100.0 * worst_drift, failures);
  std::printf("  per component: attitude NEES %.2f, position NEES %.2f (3 dof each, 95%% band [%.2f, %.2f]); accepted-feature NIS/dof %.3f\n",
              attitude_nees / runs, position_nees / runs, ssf::chiSquareQuantile(0.025, 3 * runs) / runs,
              ssf::chiSquareQuantile(0.975, 3 * runs) / runs, nis / runs);
  std::printf("  drawn start errors: pose NEES %.2f (attitude %.2f); the run's mean NEES tracks it where yaw and position are unobservable\n",
              start_nees / runs, start_attitude / runs);
  std::printf("  NEES by second since the start (attitude/position):");
  for (std::size_t b = 0; b < bin_count.size(); ++b) std::printf(" [%zu s] %.2f/%.2f", b, bin_attitude[b] / bin_count[b], bin_position[b] / bin_count[b]);
  std::printf("\n");
  std::vector<double> sigmas = noise.window_sigma;
  std::sort(sigmas.begin(), sigmas.end());
  const auto quantile = [&](double q) { return sigmas.empty() ? 0.0 : focal_px * sigmas[static_cast<std::size_t>(q * (sigmas.size() - 1))]; };
  std::printf("  feature noise vs true poses (%zu track windows): sigma %.3f px all, %.3f px gate-passing (%.1f %% of dof), per-window median %.3f p90 %.3f px; filter assumes %.2f px\n",
              sigmas.size(), focal_px * std::sqrt(noise.sum_r2 / std::max(1.0, noise.sum_dof)),
              focal_px * std::sqrt(noise.inlier_r2 / std::max(1.0, noise.inlier_dof)), 100.0 * noise.inlier_dof / std::max(1.0, noise.sum_dof),
              quantile(0.5), quantile(0.9), filter_sigma_px);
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
    if (std::strncmp(argv[i], "--draw-seed=", 12) == 0) g_draw_seed = std::strtoull(argv[i] + 12, nullptr, 10);
    if (std::strncmp(argv[i], "--ideal-features=", 17) == 0) g_ideal_features_px = g_pixel_noise_px = std::atof(argv[i] + 17);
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
