// `ssf simulate --profile car|mav|handheld --seed N --duration S --resolution WxH --out DIR`:
// renders a simulated sequence (world, motion, IMU with noise, exact ground truth) and
// writes it as an EuRoC ASL folder. Values not given on the command line come from the
// profile YAML (config/simulator/<profile>.yaml, or --config FILE).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "commands.h"
#include "progress.h"
#include "ssf/estimator/input_error.h"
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
  std::string out;         ///< output folder (must not exist)
  std::optional<std::uint64_t> seed;      ///< overrides the YAML's seed
  std::optional<double> duration_s;       ///< overrides the YAML's duration [s]
  std::string resolution;  ///< "WxH" [px], overrides the YAML's camera size
  bool color = false;      ///< BGR images instead of grayscale
};

/// config dir: $SSF_CONFIG_DIR, else the source tree's config/ this binary was built
/// from, else <prefix>/share/ssf/config beside an installed binary.
std::filesystem::path defaultConfigPath(const std::string& profile) {
  const std::filesystem::path relative = std::filesystem::path("simulator") / (profile + ".yaml");
  if (const char* env = std::getenv("SSF_CONFIG_DIR")) return std::filesystem::path(env) / relative;
  const std::filesystem::path source_tree = std::filesystem::path(SSF_CONFIG_DIR) / relative;
  std::error_code ec;
  if (std::filesystem::exists(source_tree, ec)) return source_tree;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) return exe.parent_path().parent_path() / "share" / "ssf" / "config" / relative;
  return source_tree;
}

void parseResolution(const std::string& text, int* width, int* height) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') || w < 16 ||
      h < 16 || w > 8192 || h > 8192) {
    throw InputError("command line", 0, "--resolution", "must be WxH with 16..8192 pixels each, got '" + text + "'");
  }
  *width = w;
  *height = h;
}

int runSimulate(const SimulateOptions& o) {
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
  if (o.duration_s) {
    if (!(*o.duration_s >= 0.5)) throw InputError("command line", 0, "--duration", "must be >= 0.5 s");
    config.duration_s = *o.duration_s;
  }
  if (!o.resolution.empty()) parseResolution(o.resolution, &config.camera.width, &config.camera.height);
  if (o.color) config.camera.color = true;
  if (std::filesystem::exists(o.out)) throw InputError(o.out, 0, "--out", "already exists");

  std::cerr << "ssf simulate: profile " << o.profile << ", seed " << config.seed << ", " << config.duration_s
            << " s, " << config.camera.width << "x" << config.camera.height << " at " << config.camera.rate_hz
            << " Hz, IMU " << config.imu.noise.rate_hz << " Hz (config "
            << (std::filesystem::exists(config_path) ? config_path.string() : "built-in") << ")\n";
  const simulator::Simulation simulation(config);
  ProgressPrinter progress("simulate");
  simulator::writeSimulation(simulation, o.out, [&](std::size_t done, std::size_t total) { progress.update(done, total); });
  std::cerr << "ssf simulate: wrote " << simulation.frameCount() << " frames, " << simulation.sequence().imu.size()
            << " IMU samples to " << o.out << "\n";
  return 0;
}

}  // namespace

Command registerSimulate(CLI::App& app) {
  auto options = std::make_shared<SimulateOptions>();
  CLI::App* sub = app.add_subcommand("simulate", "Render a simulated sequence (camera, IMU, ground truth) as EuRoC ASL");
  sub->add_option("--profile", options->profile, "Motion profile: car | mav | handheld")
      ->required()
      ->check(CLI::IsMember({"car", "mav", "handheld"}));
  sub->add_option("--out", options->out, "Output folder (must not exist)")->required();
  sub->add_option("--config", options->config, "Profile YAML (default: config/simulator/<profile>.yaml)");
  sub->add_option("--seed", options->seed, "Seed of the world, motion and noise");
  sub->add_option("--duration", options->duration_s, "Duration [s]");
  sub->add_option("--resolution", options->resolution, "Image size WxH [px]");
  sub->add_flag("--color", options->color, "Write colour (BGR) images");
  return {sub, [options] { return runSimulate(*options); }};
}

}  // namespace ssf::cli
