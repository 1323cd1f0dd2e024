// `ssf pretrain-flow --config FILE --data DIR... --val DIR... --out ENCODER.pt [--epochs N]
//   [--seed N] [--threads N] [--batch N] [--lr X] [--no-mirror] [--device cpu|cuda]`:
// pretrains the visual encoder of the network config with a FlowNetS decoder on the
// exact optical flow of ASL folders rendered with `ssf simulate --flow` (issue 8 item 3,
// our own FlyingChairs). Writes ENCODER.pt (best validation EPE; `ssf train --encoder`
// starts from it), ENCODER.pt.curve.csv and ENCODER.pt.curve.png (when gnuplot is
// available). Built only with SSF_WITH_TORCH.
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli_values.h"
#include "commands.h"
#include "progress.h"
#include "ssf/learned/flow_pretraining.h"
#include "ssf/learned/network_config.h"
#include "ssf/report/gnuplot.h"

namespace ssf::cli {
namespace {

struct PretrainFlowOptions {
  std::string config;                 ///< network + training YAML (visual encoder, lr, seed, threads, epochs)
  std::vector<std::string> data;      ///< training ASL folders with mav0/flow0
  std::vector<std::string> val;       ///< validation ASL folders with mav0/flow0
  std::string out;                    ///< encoder file
  std::optional<int> epochs;          ///< overrides training.epochs
  std::optional<std::uint64_t> seed;  ///< overrides training.seed
  std::optional<int> threads;         ///< overrides training.threads
  std::optional<double> learning_rate;  ///< overrides training.learning_rate
  int batch = 16;
  bool no_mirror = false;
  std::string device = "cpu";
};

void plotEpe(const learned::FlowPretrainResult& result, const std::filesystem::path& png) {
  report::GnuplotRenderer renderer;
  if (!renderer.available()) {
    std::cout << "# no EPE plot: " << renderer.unavailableReason() << "\n";
    return;
  }
  report::LinePlot plot;
  plot.title = "flow pretraining: end-point error";
  plot.x_label = "epoch";
  plot.y_label = "EPE [px]";
  report::Series train{"train", {}, {}, report::Series::Style::kLine, ""};
  report::Series val{"validation", {}, {}, report::Series::Style::kLine, ""};
  report::Series zero{"validation, zero flow", {}, {}, report::Series::Style::kLine, ""};
  for (const auto& r : result.history) {
    train.x.push_back(r.epoch);
    train.y.push_back(r.train_epe_px);
    val.x.push_back(r.epoch);
    val.y.push_back(r.val_epe_px);
    zero.x.push_back(r.epoch);
    zero.y.push_back(result.val_zero_flow_epe_px);
  }
  plot.series = {train, val, zero};
  try {
    renderer.render(plot, png, png.string() + ".plot");
    std::filesystem::remove_all(png.string() + ".plot");
    std::cout << "# EPE plot: " << png.string() << "\n";
  } catch (const std::exception& e) {
    std::cout << "# no EPE plot: " << e.what() << "\n";
  }
}

int runPretrainFlow(const PretrainFlowOptions& o) {
  learned::FlowPretrainRequest request;
  request.config = learned::loadLearnedConfig(o.config);
  if (o.epochs) request.config.training.epochs = *o.epochs;
  if (o.seed) request.config.training.seed = *o.seed;
  if (o.threads) request.config.training.threads = *o.threads;
  if (o.learning_rate) request.config.training.learning_rate = *o.learning_rate;
  learned::validateLearnedConfig(request.config, "command line");
  for (const auto& d : o.data) request.train_data.emplace_back(d);
  for (const auto& v : o.val) request.val_data.emplace_back(v);
  request.output = o.out;
  request.batch_pairs = o.batch;
  request.mirror_augmentation = !o.no_mirror;
  request.device = o.device;
  std::cout << "# config: " << o.config << "\n# effective network config\n" << learned::toYaml(request.config);
  request.log = [](const std::string& line) { std::cout << line << std::endl; };
  auto progress = std::make_shared<ProgressPrinter>("pretrain-flow");
  request.progress = [progress](std::size_t done, std::size_t total) { progress->update(done, total); };
  const learned::FlowPretrainResult result = learned::pretrainEncoderOnFlow(request);
  std::cout << "pretrained in " << result.seconds << " s on " << result.train_pairs << " pairs; best epoch "
            << result.best_epoch << ": validation EPE " << result.best_val_epe_px << " px (zero flow "
            << result.val_zero_flow_epe_px << " px, " << result.val_pairs << " pairs)\n"
            << "encoder: " << o.out << "\nEPE curve: " << result.curve_csv.string() << "\n";
  plotEpe(result, o.out + ".curve.png");
  return 0;
}

}  // namespace

Command registerPretrainFlow(CLI::App& app) {
  auto options = std::make_shared<PretrainFlowOptions>();
  CLI::App* sub =
      app.add_subcommand("pretrain-flow", "Pretrain the visual encoder on simulator optical flow (FlowNetS decoder)");
  sub->add_option("--config", options->config, "Network + training YAML (e.g. config/network/default.yaml)")
      ->required();
  sub->add_option("--data", options->data, "Training ASL folders rendered with `ssf simulate --flow`")->required();
  sub->add_option("--val", options->val, "Held-out validation ASL folders with flow")->required();
  sub->add_option("--out", options->out, "Encoder file to write (best validation EPE)")->required();
  sub->add_option("--epochs", options->epochs, "Epochs (overrides the config)");
  sub->add_option("--seed", options->seed, "Seed (overrides the config)")->check(WholeNumber());
  sub->add_option("--threads", options->threads, "Torch threads (overrides the config)");
  sub->add_option("--lr", options->learning_rate, "Adam learning rate (overrides the config)");
  sub->add_option("--batch", options->batch, "Frame pairs per step")->check(CLI::PositiveNumber);
  sub->add_flag("--no-mirror", options->no_mirror, "No left-right mirroring augmentation");
  sub->add_option("--device", options->device, "cpu | cuda")->check(CLI::IsMember({"cpu", "cuda"}));
  return {sub, [options] { return runPretrainFlow(*options); }};
}

}  // namespace ssf::cli
