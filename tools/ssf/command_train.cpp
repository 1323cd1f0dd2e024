// `ssf train --config FILE --data DIR... --val DIR... --out MODEL [--variant vo|direct|soft|hard]
//   [--epochs N] [--seed N] [--resume CKPT] [--device cpu|cuda] [--threads N] [--max-frames N]
//   [--max-pairs N] [--encoder ENCODER.pt] [--data-list FILE] [--val-list FILE]`:
// trains the selective-fusion network (learned/) on EuRoC ASL folders with ground
// truth, validating on held-out folders each epoch. Writes MODEL (best on validation),
// MODEL.ckpt (resume), MODEL.curve.csv and MODEL.curve.png (loss curves, when gnuplot
// is available). Built only with SSF_WITH_TORCH.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli_values.h"
#include "commands.h"
#include "progress.h"
#include "ssf/core/input_error.h"
#include "ssf/learned/network_config.h"
#include "ssf/learned/training.h"
#include "ssf/report/gnuplot.h"

#ifndef SSF_CONFIG_DIR
#define SSF_CONFIG_DIR ""
#endif

namespace ssf::cli {
namespace {

struct TrainOptions {
  std::string config;                     ///< network + training YAML; default config/network/default.yaml
  std::vector<std::string> data;          ///< training ASL folders
  std::vector<std::string> val;           ///< validation ASL folders
  std::string out;                        ///< model file
  bool print_config = false;              ///< print the effective network + training config and exit
  std::string variant;                    ///< overrides network.fusion.variant
  std::optional<int> epochs;              ///< overrides training.epochs
  std::optional<std::uint64_t> seed;      ///< overrides training.seed
  std::optional<int> threads;             ///< overrides training.threads
  std::optional<int> max_frames;          ///< overrides training.max_frames_per_sequence
  std::optional<int> max_pairs;           ///< overrides training.max_train_pairs
  std::string data_list;                  ///< file of training folders, one per line (added to --data)
  std::string val_list;                   ///< file of validation folders (added to --val)
  std::string resume;                     ///< MODEL.ckpt of an earlier run
  std::string encoder;                    ///< pretrained visual encoder (ssf pretrain-flow)
  std::string device = "cpu";
};

/// $SSF_CONFIG_DIR, else the source tree's config/, else <prefix>/share/ssf/config.
std::filesystem::path defaultNetworkConfig() {
  const std::filesystem::path relative = std::filesystem::path("network") / "default.yaml";
  if (const char* env = std::getenv("SSF_CONFIG_DIR")) return std::filesystem::path(env) / relative;
  const std::filesystem::path source_tree = std::filesystem::path(SSF_CONFIG_DIR) / relative;
  std::error_code ec;
  if (std::filesystem::exists(source_tree, ec)) return source_tree;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) return exe.parent_path().parent_path() / "share" / "ssf" / "config" / relative;
  return source_tree;
}

void plotCurves(const learned::TrainResult& result, const std::filesystem::path& png) {
  report::GnuplotRenderer renderer;
  if (!renderer.available()) {
    std::cout << "# no loss plot: " << renderer.unavailableReason() << "\n";
    return;
  }
  report::LinePlot plot;
  plot.title = "training and validation loss";
  plot.x_label = "epoch";
  plot.y_label = "loss";
  report::Series train{"train", {}, {}, report::Series::Style::kLine, ""};
  report::Series val{"validation (clean + degraded)", {}, {}, report::Series::Style::kLine, ""};
  for (const auto& r : result.history) {
    train.x.push_back(r.epoch);
    train.y.push_back(r.train_loss);
    val.x.push_back(r.epoch);
    val.y.push_back(r.val_loss);
  }
  plot.series = {train, val};
  try {
    renderer.render(plot, png, png.string() + ".plot");
    std::filesystem::remove_all(png.string() + ".plot");
    std::cout << "# loss plot: " << png.string() << "\n";
  } catch (const std::exception& e) {
    std::cout << "# no loss plot: " << e.what() << "\n";
  }
}

/// One folder per line (blank lines and # comments skipped); each must exist.
void appendFolderList(const std::filesystem::path& list, const std::string& option,
                      std::vector<std::filesystem::path>& folders) {
  std::ifstream in(list);
  if (!in) throw InputError(list.string(), 0, option, "cannot open the folder list");
  std::string line;
  for (std::int64_t number = 1; std::getline(in, line); ++number) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::string folder = line.substr(first, line.find_last_not_of(" \t\r") + 1 - first);
    if (!std::filesystem::is_directory(folder)) throw InputError(list.string(), number, option, "'" + folder + "' is not a folder");
    folders.emplace_back(folder);
  }
}

int runTrain(const TrainOptions& o) {
  const std::filesystem::path config_path = o.config.empty() ? defaultNetworkConfig() : std::filesystem::path(o.config);
  learned::TrainRequest request;
  request.config = learned::loadLearnedConfig(config_path);
  if (!o.variant.empty()) request.config.network.fusion.variant = *learned::fusionVariantFromString(o.variant);
  if (o.epochs) request.config.training.epochs = *o.epochs;
  if (o.seed) request.config.training.seed = *o.seed;
  if (o.threads) request.config.training.threads = *o.threads;
  if (o.max_frames) request.config.training.max_frames_per_sequence = *o.max_frames;
  if (o.max_pairs) request.config.training.max_train_pairs = *o.max_pairs;
  learned::validateLearnedConfig(request.config, "command line");
  if (o.print_config) {
    std::cout << "# ssf train: effective settings (" << config_path.string() << " and the command line)\n"
              << learned::toYaml(request.config);
    return 0;
  }
  requireGiven(o.out, "--out");
  for (const auto& d : o.data) request.train_data.emplace_back(d);
  for (const auto& v : o.val) request.val_data.emplace_back(v);
  if (!o.data_list.empty()) appendFolderList(o.data_list, "--data-list", request.train_data);
  if (!o.val_list.empty()) appendFolderList(o.val_list, "--val-list", request.val_data);
  request.output = o.out;
  if (!o.resume.empty()) request.resume = std::filesystem::path(o.resume);
  if (!o.encoder.empty()) request.encoder = std::filesystem::path(o.encoder);
  request.device = o.device;
  std::cout << "# config: " << config_path.string() << "\n# effective network config\n"
            << learned::toYaml(request.config);
  request.log = [](const std::string& line) { std::cout << line << std::endl; };
  auto progress = std::make_shared<ProgressPrinter>("train");
  request.progress = [progress](std::size_t done, std::size_t total) { progress->update(done, total); };
  const learned::TrainResult result = learned::trainNetwork(request);
  std::cout << "trained in " << result.seconds << " s; best epoch " << result.best_epoch << " (val loss "
            << result.best_val_loss << ")" << (result.stopped_early ? ", stopped early" : "") << "\n";
  if (!result.history.empty() && result.best_epoch >= 0) {
    for (const auto& r : result.history) {
      if (r.epoch != result.best_epoch) continue;
      std::cout << "best validation: clean t " << r.val_t_err_m << " m, r " << r.val_r_err_deg
                << " deg; degraded t " << r.val_deg_t_err_m << " m, r " << r.val_deg_r_err_deg << " deg\n";
    }
  }
  std::cout << "model: " << o.out << "\ncheckpoint: " << result.checkpoint.string()
            << "\nloss curve: " << result.curve_csv.string() << "\n";
  plotCurves(result, o.out + ".curve.png");
  return 0;
}

}  // namespace

Command registerTrain(CLI::App& app) {
  auto options = std::make_shared<TrainOptions>();
  CLI::App* sub = app.add_subcommand("train", "Train the selective-fusion network on ASL folders");
  sub->add_option("--config", options->config, "Network + training YAML (default: config/network/default.yaml)");
  sub->add_option("--data", options->data, "Training EuRoC ASL folders (with ground truth)");
  sub->add_option("--val", options->val, "Held-out validation ASL folders");
  sub->add_option("--data-list", options->data_list, "File listing training folders, one per line");
  sub->add_option("--val-list", options->val_list, "File listing validation folders, one per line");
  sub->add_option("--out", options->out, "Model file to write (best on validation; required)");
  addPrintConfigFlag(sub, &options->print_config);
  sub->add_option("--variant", options->variant, "Fusion: vo | direct | soft | hard (overrides the config)")
      ->check(CLI::IsMember({"vo", "direct", "soft", "hard"}));
  sub->add_option("--epochs", options->epochs, "Maximum epochs (overrides the config)");
  sub->add_option("--seed", options->seed, "Seed (overrides the config)")->check(WholeNumber());
  sub->add_option("--threads", options->threads, "Torch threads (overrides the config)");
  sub->add_option("--max-frames", options->max_frames, "Use only the first N frames of each sequence");
  sub->add_option("--max-pairs", options->max_pairs,
                  "Train on a seeded random subset of about N frame pairs (nested across N)");
  sub->add_option("--resume", options->resume, "Continue from MODEL.ckpt of an earlier run");
  sub->add_option("--encoder", options->encoder,
                  "Start the visual encoder from a pretrained encoder file (ssf pretrain-flow)");
  sub->add_option("--device", options->device, "cpu | cuda")->check(CLI::IsMember({"cpu", "cuda"}));
  return {sub, [options] { return runTrain(*options); }};
}

}  // namespace ssf::cli
