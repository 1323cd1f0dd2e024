#pragma once
// Pretraining the visual encoder on exact simulator optical flow (issue 8 item 3: the
// paper starts from FlowNet weights pretrained on FlyingChairs, which cannot be had
// here). The FlowNetS encoder of config.network.visual gets a FlowNetS refinement
// decoder (learned/src/flow_decoder.h) and is trained with FlowNetS' multi-scale EPE
// loss on consecutive frame pairs of ASL folders rendered with `ssf simulate --flow`.
// Torch-free interface; the loop is in learned/src/flow_pretrainer.cpp. Writes:
//   <output>            the encoder (conv1..conv6) of the best validation EPE, for
//                       `ssf train --encoder` (format: learned/src/encoder_checkpoint.h)
//   <output>.curve.csv  one row per epoch
// Both atomically after each epoch.
//
// Settings taken from config.training: epochs, learning_rate (Adam), weight_decay,
// grad_clip, seed, threads. The batch is `batch_pairs` frame pairs.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "ssf/learned/network_config.h"

namespace ssf::learned {

struct FlowPretrainRequest {
  LearnedConfig config;
  std::vector<std::filesystem::path> train_data;  ///< ASL folders with mav0/flow0
  std::vector<std::filesystem::path> val_data;    ///< held-out folders with mav0/flow0
  std::filesystem::path output;                   ///< encoder file
  int batch_pairs = 16;                           ///< frame pairs per step
  bool mirror_augmentation = true;                ///< left-right mirroring with probability 0.5 (seeded)
  std::string device = "cpu";                     ///< cpu | cuda
  std::function<void(const std::string&)> log;
  std::function<void(std::size_t done, std::size_t total)> progress;  ///< training steps
};

struct FlowEpochRecord {
  int epoch = 0;
  double train_loss = 0.0;         ///< multi-scale EPE loss (flow / 20 units)
  double train_epe_px = 0.0;       ///< full-resolution EPE of the training batches [px]
  double val_epe_px = 0.0;         ///< full-resolution EPE on validation, known pixels [px]
  double seconds = 0.0;
  double pairs_per_minute = 0.0;
};

struct FlowPretrainResult {
  std::vector<FlowEpochRecord> history;
  int best_epoch = -1;
  double best_val_epe_px = 0.0;
  double val_zero_flow_epe_px = 0.0;  ///< EPE of predicting zero flow: mean |flow| of validation [px]
  std::size_t train_pairs = 0;
  std::size_t val_pairs = 0;
  double seconds = 0.0;
  std::filesystem::path curve_csv;
};

/// Throws InputError for missing or malformed flow data or an unavailable device.
FlowPretrainResult pretrainEncoderOnFlow(const FlowPretrainRequest& request);

std::string flowCurveCsvHeader();

}  // namespace ssf::learned
