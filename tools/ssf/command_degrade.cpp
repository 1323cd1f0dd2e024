// `ssf degrade IN --out OUT [--preset NAME | --config FILE] [--seed N]`: writes a
// degraded copy of a dataset as an EuRoC ASL folder, with labels.csv (what was done
// to each frame, degradations/include/ssf/degradations/labels.h) and
// degradations.yaml (the effective configuration, seed included) beside mav0/.
// The whole folder appears at once (built under a temporary name and renamed).
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "cli_values.h"
#include "commands.h"
#include "progress.h"
#include "ssf/datasets/atomic_output.h"
#include "ssf/datasets/dataset.h"
#include "ssf/datasets/euroc.h"
#include "ssf/degradations/degradation_config.h"
#include "ssf/degradations/degraded_sequence.h"
#include "ssf/core/input_error.h"

namespace ssf::cli {
namespace {

struct DegradeOptions {
  std::string input;                  ///< dataset folder (EuRoC ASL or KITTI raw)
  std::string output;                 ///< folder to create; must not exist
  std::string preset;                 ///< built-in preset: none | vision | all
  std::string config_file;            ///< YAML config (config/degradations/README.md)
  std::optional<std::uint64_t> seed;  ///< overrides the config's seed
  bool color = false;                 ///< load and write colour images (default grayscale, as EuRoC)
  bool print_config = false;          ///< print the effective degradation config and exit
};

DegradationConfig effectiveConfig(const DegradeOptions& options) {
  DegradationConfig config = options.config_file.empty() ? degradationPreset(options.preset.empty() ? "all" : options.preset)
                                                         : loadDegradationConfig(options.config_file);
  if (options.seed) config.seed = *options.seed;
  return config;
}

void printSummary(const DegradedSequence& degraded) {
  std::cout << "frames " << degraded.labels().size() << ", kept " << degraded.degraded().cameras.front().frames.size()
            << "; IMU samples " << degraded.clean().imu.size() << ", kept " << degraded.degraded().imu.size() << "\n";
  for (const DegradationKind kind : allDegradationKinds()) {
    std::size_t count = 0;
    for (const FrameLabel& label : degraded.labels()) count += label.has(kind);
    std::cout << "  " << toString(kind) << ": " << count << " frames\n";
  }
}

int runDegrade(const DegradeOptions& options) {
  if (options.print_config) {
    std::cout << toYaml(effectiveConfig(options));
    return 0;
  }
  requireGiven(options.input, "input");
  requireGiven(options.output, "--out");
  // Fail before the (long) work rather than after it.
  if (std::filesystem::exists(options.output)) {
    throw InputError(options.output, 0, "", "output already exists; choose a new folder or remove it");
  }
  requireCreatable(options.output, "--out");
  const DegradationConfig config = effectiveConfig(options);
  std::cout << "# effective degradation config\n" << toYaml(config);

  const DegradedSequence degraded(readDataset(options.input), config);
  if (degraded.degraded().cameras.empty()) throw InputError(options.input, 0, "", "dataset has no camera");

  // Stage everything in one temporary folder so OUT appears complete or not at all.
  AtomicDirectory staging(options.output);
  const std::filesystem::path asl = staging.path() / "asl";
  ProgressPrinter progress("degrade");
  writeEurocAsl(
      degraded.degraded(), asl,
      [&](std::size_t camera, std::size_t frame) { return degraded.loadImage(camera, frame, options.color); },
      [&](std::size_t done, std::size_t total) { progress.update(done, total); });
  for (const auto& entry : std::filesystem::directory_iterator(asl)) {
    std::filesystem::rename(entry.path(), staging.path() / entry.path().filename());
  }
  std::filesystem::remove(asl);
  writeLabelsCsv(degraded.labels(), staging.path() / "labels.csv");
  writeFileAtomically(staging.path() / "degradations.yaml", [&](std::ostream& out) { out << toYaml(config); });
  staging.commit();

  printSummary(degraded);
  std::cout << "wrote " << options.output << " (mav0/, labels.csv, degradations.yaml)\n";
  return 0;
}

}  // namespace

Command registerDegrade(CLI::App& app) {
  auto options = std::make_shared<DegradeOptions>();
  CLI::App* sub = app.add_subcommand("degrade", "Write a degraded copy of a dataset (EuRoC ASL) with per-frame labels");
  sub->add_option("input", options->input, "Dataset folder (EuRoC ASL or KITTI raw; required)");
  sub->add_option("--out,-o", options->output, "Output folder (must not exist; required)");
  addPrintConfigFlag(sub, &options->print_config);
  auto* preset = sub->add_option("--preset", options->preset, "Built-in preset: none, vision, all (default all)")
                     ->check(CLI::IsMember({"none", "vision", "all"}));
  sub->add_option("--config", options->config_file, "Degradation YAML (config/degradations/)")
      ->check(CLI::ExistingFile)
      ->excludes(preset);
  sub->add_option("--seed", options->seed, "Seed for every random choice (overrides the config's)")
      ->check(WholeNumber());
  sub->add_flag("--color", options->color, "Load and write colour images");
  return {sub, [options] { return runDegrade(*options); }};
}

}  // namespace ssf::cli
