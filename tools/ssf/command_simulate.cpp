// `ssf simulate --profile car|mav|handheld --seed N --duration S --resolution WxH --out DIR`:
// renders a simulated sequence (world, motion, IMU with noise, exact ground truth) and
// writes it as an EuRoC ASL folder. Values not given on the command line come from the
// profile YAML (config/simulator/<profile>.yaml, or --config FILE).
//
// Real motions (simulator/README.md, "Real motions"):
//  `ssf simulate --trajectory EUROC_DIR --out DIR [--resolution WxH] [--seed N] [--max-frames N]`
//    keeps the flight's real IMU and ground truth (copied byte for byte) and renders cam0
//    at 20 Hz along the ground truth (camera: config/simulator/euroc_cam0.yaml; render
//    settings: the mav profile YAML); default 376x240 (half of the real 752x480).
//  `ssf simulate --trajectory POSES.txt --times TIMES.txt --out DIR [...]`
//    fits a spline to a KITTI odometry drive, synthesizes 100 Hz IMU and renders 10 Hz
//    images (camera and IMU mounting: config/simulator/kitti_cam0.yaml; IMU noise and
//    render settings: the car profile YAML); default 620x188 (half of 1241x376).
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli_values.h"
#include "commands.h"
#include "progress.h"
#include "ssf/datasets/atomic_output.h"
#include "ssf/datasets/sensor_yaml.h"
#include "ssf/core/input_error.h"
#include "ssf/simulator/flow_ground_truth.h"
#include "ssf/simulator/real_motion.h"
#include "ssf/simulator/simulation.h"
#include "ssf/simulator/simulation_config.h"

#ifndef SSF_CONFIG_DIR
#define SSF_CONFIG_DIR ""
#endif

namespace ssf::cli {
namespace {

struct SimulateOptions {
  std::string profile;     ///< car | mav | handheld
  std::string config;      ///< profile YAML; default <config dir>/simulator/<profile>.yaml
  bool print_config = false;  ///< print the effective SimulationConfig and exit
  std::string out;         ///< output folder (must not exist)
  std::optional<std::uint64_t> seed;      ///< overrides the YAML's seed
  std::optional<double> duration_s;       ///< overrides the YAML's duration [s]
  std::string resolution;  ///< "WxH" [px], overrides the YAML's camera size
  bool color = false;      ///< BGR images instead of grayscale
  bool flow = false;       ///< also write exact forward optical flow per frame pair (mav0/flow0)
  std::string trajectory;  ///< real motion: a EuRoC ASL folder, or a KITTI poses file (with --times)
  std::string times;       ///< KITTI frame times [s], one per line
  std::string camera;      ///< sensor.yaml of the camera (T_BS, intrinsics); default per real-motion kind
  std::size_t max_frames = 0;  ///< real motion: render only the first N frames (0 = all)
  std::optional<int> threads;  ///< render threads per frame (0 = hardware concurrency); overrides YAML render.threads
};

/// config dir: $SSF_CONFIG_DIR, else the source tree's config/ this binary was built
/// from, else <prefix>/share/ssf/config beside an installed binary.
std::filesystem::path defaultConfigFile(const std::filesystem::path& relative) {
  if (const char* env = std::getenv("SSF_CONFIG_DIR")) return std::filesystem::path(env) / relative;
  const std::filesystem::path source_tree = std::filesystem::path(SSF_CONFIG_DIR) / relative;
  std::error_code ec;
  if (std::filesystem::exists(source_tree, ec)) return source_tree;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) return exe.parent_path().parent_path() / "share" / "ssf" / "config" / relative;
  return source_tree;
}

std::filesystem::path defaultConfigPath(const std::string& profile) {
  return defaultConfigFile(std::filesystem::path("simulator") / (profile + ".yaml"));
}

/// --resolution was checked by ImageSize() when the command line was parsed.
void parseResolution(const std::string& text, int* width, int* height) {
  if (!parseImageSize(text, width, height)) throw InputError("command line", 0, "--resolution", "bad size '" + text + "'");
}

/// --out is checked before rendering, not when the first file is written.
void requireNewOutputFolder(const std::string& out) {
  if (std::filesystem::exists(out)) throw InputError(out, 0, "--out", "already exists");
  requireCreatable(out, "--out");
}

/// Profile YAML for the real-motion modes (render and IMU settings, seed).
simulator::SimulationConfig realMotionConfig(const SimulateOptions& o, simulator::MotionProfile profile,
                                             const std::string& profile_name) {
  const std::filesystem::path path = o.config.empty() ? defaultConfigPath(profile_name) : std::filesystem::path(o.config);
  simulator::SimulationConfig config = std::filesystem::exists(path) || !o.config.empty()
                                           ? simulator::loadSimulationConfig(path)
                                           : simulator::defaultSimulationConfig(profile);
  if (o.seed) config.seed = *o.seed;
  if (o.threads) config.render.threads = *o.threads;
  return config;
}

CameraCalibration realMotionCamera(const SimulateOptions& o, const std::string& default_file) {
  const std::filesystem::path path =
      o.camera.empty() ? defaultConfigFile(std::filesystem::path("simulator") / default_file) : std::filesystem::path(o.camera);
  return readCameraSensorYaml(path, "cam0");
}

/// With --flow: exact forward flow of every consecutive frame pair into <out>/mav0/flow0
/// (simulator/include/ssf/simulator/flow_ground_truth.h has the layout and .flo format).
template <typename AnySimulation>
void writeFlowIfAsked(const SimulateOptions& o, const AnySimulation& simulation) {
  if (!o.flow) return;
  std::vector<TimestampNs> stamps;
  for (const auto& frame : simulation.sequence().cameras.front().frames) stamps.push_back(frame.t_ns);
  const std::filesystem::path out = std::filesystem::path(o.out) / "mav0" / "flow0";
  ProgressPrinter progress("flow");
  simulator::writeFlowSequence(
      simulation.renderer(), stamps, [&](std::size_t i) { return simulation.cameraPose(i); }, out, {},
      [&](std::size_t done, std::size_t total) { progress.update(done, total); });
  std::cerr << "ssf simulate: wrote " << (stamps.empty() ? 0 : stamps.size() - 1) << " flow fields to " << out.string()
            << "\n";
}

int runRealMotion(const SimulateOptions& o) {
  if (o.print_config) throw InputError("command line", 0, "--print-config", "prints profile settings; not with --trajectory");
  requireGiven(o.out, "--out");
  if (!o.profile.empty()) throw InputError("command line", 0, "--profile", "cannot be combined with --trajectory");
  if (o.duration_s) throw InputError("command line", 0, "--duration", "real motions use --max-frames instead");
  if (o.flow) throw InputError("command line", 0, "--flow", "is not available with --trajectory yet");
  requireNewOutputFolder(o.out);
  ProgressPrinter progress("simulate");
  auto report = [&](std::size_t done, std::size_t total) { progress.update(done, total); };
  if (std::filesystem::is_directory(o.trajectory)) {
    if (!o.times.empty()) throw InputError("command line", 0, "--times", "only for a KITTI poses file");
    const simulator::SimulationConfig config = realMotionConfig(o, simulator::MotionProfile::kMav, "mav");
    simulator::EurocFlightOptions options;
    options.camera = realMotionCamera(o, "euroc_cam0.yaml");
    if (!o.resolution.empty()) parseResolution(o.resolution, &options.width, &options.height);
    options.max_frames = o.max_frames;
    options.render = config.render;
    options.seed = config.seed;
    const simulator::EurocFlightSimulation simulation(o.trajectory, options);
    std::cerr << "ssf simulate: real EuRoC flight " << o.trajectory << ", " << simulation.frameCount() << " frames "
              << options.width << "x" << options.height << " at " << options.rate_hz << " Hz, seed " << options.seed
              << ", real IMU (" << simulation.sequence().imu.size() << " samples) kept; room clearance "
              << simulation.minClearance() << " m\n";
    simulator::writeEurocFlightSimulation(simulation, o.out, report);
    writeFlowIfAsked(o, simulation);
    std::cerr << "ssf simulate: wrote " << simulation.frameCount() << " frames to " << o.out << "\n";
    return 0;
  }
  if (o.times.empty()) {
    throw InputError("command line", 0, "--times", "a KITTI poses file needs its times file (or give a EuRoC folder)");
  }
  const simulator::SimulationConfig config = realMotionConfig(o, simulator::MotionProfile::kCar, "car");
  simulator::KittiDriveOptions options;
  options.camera = realMotionCamera(o, "kitti_cam0.yaml");
  if (!o.resolution.empty()) parseResolution(o.resolution, &options.width, &options.height);
  options.max_frames = o.max_frames;
  options.render = config.render;
  options.imu.noise = config.imu.noise;
  options.imu.add_noise = config.imu.add_noise;
  options.imu.gyro_bias_initial_std = config.imu.gyro_bias_initial_std;
  options.imu.accel_bias_initial_std = config.imu.accel_bias_initial_std;
  options.start_time_ns = config.start_time_ns;
  options.seed = config.seed;
  const simulator::KittiPoses poses = simulator::readKittiPoses(o.trajectory, o.times);
  const simulator::KittiDriveSimulation simulation(poses, options);
  const simulator::SplineFitResiduals r = simulation.residuals();
  std::cerr << "ssf simulate: real KITTI drive " << o.trajectory << ", " << simulation.frameCount() << " frames "
            << options.width << "x" << options.height << ", IMU " << options.imu.noise.rate_hz << " Hz ("
            << simulation.sequence().imu.size() << " samples), seed " << options.seed
            << "; spline vs poses: position RMS " << r.position_rms_m * 100.0 << " cm (max "
            << r.position_max_m * 100.0 << "), rotation RMS " << r.rotation_rms_rad * 57.29577951308232
            << " deg (max " << r.rotation_max_rad * 57.29577951308232 << ")\n";
  simulator::writeKittiDriveSimulation(simulation, o.out, report);
  writeFlowIfAsked(o, simulation);
  std::cerr << "ssf simulate: wrote " << simulation.frameCount() << " frames to " << o.out << "\n";
  return 0;
}

int runSimulate(const SimulateOptions& o) {
  if (!o.trajectory.empty()) return runRealMotion(o);
  if (o.profile.empty()) throw InputError("command line", 0, "--profile", "give --profile or --trajectory");
  if (!o.times.empty() || !o.camera.empty() || o.max_frames > 0) {
    throw InputError("command line", 0, "--times/--camera/--max-frames", "only with --trajectory");
  }
  const auto profile = simulator::motionProfileFromString(o.profile);
  if (!profile) throw InputError("command line", 0, "--profile", "must be car, mav or handheld");
  const std::filesystem::path config_path =
      o.config.empty() ? defaultConfigPath(o.profile) : std::filesystem::path(o.config);
  simulator::SimulationConfig config = std::filesystem::exists(config_path) || !o.config.empty()
                                           ? simulator::loadSimulationConfig(config_path)
                                           : simulator::defaultSimulationConfig(*profile);
  if (config.profile != *profile) {
    throw InputError(config_path.string(), 0, "profile",
                     "is " + simulator::toString(config.profile) + " but --profile asks for " + o.profile);
  }
  if (o.seed) config.seed = *o.seed;
  if (o.threads) config.render.threads = *o.threads;
  if (o.duration_s) config.duration_s = *o.duration_s;  // range checked when parsed (cli_values.h)
  if (!o.resolution.empty()) parseResolution(o.resolution, &config.camera.width, &config.camera.height);
  if (o.color) config.camera.color = true;
  if (o.print_config) {
    std::cout << "# ssf simulate: effective settings (" << (std::filesystem::exists(config_path) ? config_path.string() : "built-in")
              << " and the command line)\n" << simulator::toYaml(config);
    return 0;
  }
  requireGiven(o.out, "--out");
  requireNewOutputFolder(o.out);

  std::cerr << "ssf simulate: profile " << o.profile << ", seed " << config.seed << ", " << config.duration_s
            << " s, " << config.camera.width << "x" << config.camera.height << " at " << config.camera.rate_hz
            << " Hz, IMU " << config.imu.noise.rate_hz << " Hz (config "
            << (std::filesystem::exists(config_path) ? config_path.string() : "built-in") << ")\n";
  const simulator::Simulation simulation(config);
  ProgressPrinter progress("simulate");
  simulator::writeSimulation(simulation, o.out, [&](std::size_t done, std::size_t total) { progress.update(done, total); });
  writeFlowIfAsked(o, simulation);
  std::cerr << "ssf simulate: wrote " << simulation.frameCount() << " frames, " << simulation.sequence().imu.size()
            << " IMU samples to " << o.out << "\n";
  return 0;
}

}  // namespace

Command registerSimulate(CLI::App& app) {
  auto options = std::make_shared<SimulateOptions>();
  CLI::App* sub = app.add_subcommand("simulate", "Render a simulated sequence (camera, IMU, ground truth) as EuRoC ASL");
  sub->add_option("--profile", options->profile, "Motion profile: car | mav | handheld")
      ->check(CLI::IsMember({"car", "mav", "handheld"}));
  sub->add_option("--out", options->out, "Output folder (must not exist; required)");
  addPrintConfigFlag(sub, &options->print_config);
  sub->add_option("--config", options->config, "Profile YAML (default: config/simulator/<profile>.yaml)");
  sub->add_option("--seed", options->seed, "Seed of the world, motion and noise")->check(WholeNumber());
  sub->add_option("--duration", options->duration_s, "Duration [s]")
      ->check(FiniteNumber(kMinDurationS, kMaxDurationS));
  sub->add_option("--resolution", options->resolution,
                  "Image size WxH [px] (--trajectory defaults: EuRoC 376x240, KITTI 620x188)")
      ->check(ImageSize());
  sub->add_flag("--color", options->color, "Write colour (BGR) images");
  sub->add_flag("--flow", options->flow, "Also write exact optical flow per frame pair (.flo + validity PNG) to mav0/flow0");
  sub->add_option("--trajectory", options->trajectory,
                  "Real motion instead of a profile: a EuRoC ASL folder (real IMU kept) or a KITTI poses file");
  sub->add_option("--times", options->times, "KITTI times file for --trajectory POSES.txt");
  sub->add_option("--camera", options->camera,
                  "Camera sensor.yaml (T_BS = camera->IMU, intrinsics) for --trajectory "
                  "(default config/simulator/euroc_cam0.yaml or kitti_cam0.yaml)");
  sub->add_option("--max-frames", options->max_frames, "With --trajectory: render only the first N frames")
      ->check(WholeNumber());
  sub->add_option("--threads", options->threads,
                  "Render threads per frame (0 = all cores; default: the YAML's render.threads, 1); "
                  "images are byte-identical for any count")
      ->check(CLI::Range(0, 256));
  return {sub, [options] { return runSimulate(*options); }};
}

}  // namespace ssf::cli
