// `ssf <command> --print-config`: the effective settings (defaults, the files given and
// the command line) as YAML that the library's readers take back to the same values.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_run.h"
#include "ssf/degradations/degradation_config.h"
#include "ssf/estimator/msckf_config.h"
#include "ssf/estimator/optimizer/sliding_window_config.h"
#include "ssf/frontends/tracker_config.h"
#include "ssf/simulator/simulation_config.h"

namespace ssf {
namespace {

using test::quoted;
using test::runSsf;
namespace fs = std::filesystem;

fs::path writeFile(const std::string& name, const std::string& text) {
  const fs::path path = fs::temp_directory_path() / ("ssf_print_config_" + name);
  std::ofstream(path) << text;
  return path;
}

// The part of a printout after the line starting with `marker` and before the next "# ---".
std::string section(const std::string& printout, const std::string& marker) {
  std::istringstream in(printout);
  std::string line, out;
  bool inside = false;
  while (std::getline(in, line)) {
    if (line.rfind("# ---", 0) == 0) inside = line.rfind(marker, 0) == 0;
    else if (inside) out += line + "\n";
  }
  return out;
}

TEST(PrintConfig, SimulateWithCommandLineOverrides) {
  const test::CommandResult r = runSsf("simulate --profile mav --seed 5 --duration 12 --resolution 320x240 --print-config", false);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const simulator::SimulationConfig c = simulator::parseSimulationConfig(r.output, "printout");
  EXPECT_EQ(c.profile, simulator::MotionProfile::kMav);
  EXPECT_EQ(c.seed, 5u);
  EXPECT_EQ(c.duration_s, 12.0);
  EXPECT_EQ(c.camera.width, 320);
  // Everything else is the profile file's: the printout reads back to itself.
  EXPECT_EQ(r.output.substr(r.output.find('\n') + 1), simulator::toYaml(c));
}

TEST(PrintConfig, DegradeShowsTheFileOverThePreset) {
  const fs::path file = writeFile("degrade.yaml", "preset: vision\nseed: 3\nocclusion:\n  probability: 0.3\n");
  const test::CommandResult r = runSsf("degrade --config " + quoted(file) + " --print-config", false);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const DegradationConfig c = parseDegradationConfig(r.output, "printout");
  EXPECT_EQ(c.occlusion.event.probability, 0.3);
  EXPECT_EQ(c.blur_noise.event.probability, degradationPreset("vision").blur_noise.event.probability);
  EXPECT_EQ(c.seed, 3u);
}

TEST(PrintConfig, RunShowsTrackerEstimatorAndStart) {
  const fs::path estimator = writeFile("estimator.yaml", "msckf:\n  max_clones: 17\nsliding_window:\n  window_size: 7\n");
  const fs::path frontend = writeFile("klt.yaml", "klt:\n  max_features: 77\n");
  const test::CommandResult r = runSsf("run -e msckf --estimator-config " + quoted(estimator) + " --frontend-config " +
                                           quoted(frontend) + " --init dynamic --print-config",
                                       false);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const FeatureTrackerOptions tracker = parseFeatureTrackerOptions(section(r.output, "# --- feature tracker"), "printout");
  EXPECT_EQ(tracker.klt.max_features, 77);
  const fs::path printed = writeFile("printed.yaml", section(r.output, "# --- estimator"));
  MsckfEstimatorOptions msckf;
  applyMsckfConfig(printed.string(), msckf);
  EXPECT_EQ(msckf.filter.max_clones, 17);
  EXPECT_EQ(msckf.initialization, InitializationMode::kDynamic) << "--init wins over the file";
  const optimizer::SlidingWindowOptions window = optimizer::loadSlidingWindowOptions(printed);
  EXPECT_EQ(window.window_size, 7);
  EXPECT_EQ(window.initialization, InitializationMode::kDynamic);
}

TEST(PrintConfig, RunWithoutItStillNeedsDatasetAndOut) {
  const test::CommandResult r = runSsf("run -e msckf");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("dataset"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("is required"), std::string::npos) << r.output;
}

TEST(PrintConfig, BadFileIsRefusedWithItsLine) {
  const fs::path estimator = writeFile("bad.yaml", "msckf:\n  max_clones: 11\n  max_clonez: 3\n");
  const test::CommandResult r = runSsf("run -e msckf --estimator-config " + quoted(estimator) + " --print-config");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(estimator.string() + ":3"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("did you mean 'max_clones'"), std::string::npos) << r.output;
}

#ifdef SSF_CLI_HAS_TORCH
TEST(PrintConfig, TrainShowsTheNetworkAndTraining) {
  const test::CommandResult r = runSsf("train --epochs 3 --variant hard --print-config", false);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("    variant: hard  #"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("  epochs: 3\n"), std::string::npos) << r.output;
}
#endif

}  // namespace
}  // namespace ssf
