#pragma once
// Training the selective-fusion network (torch-free interface; the loop is in
// learned/src/trainer.cpp). Writes, next to `output`:
//   <output>            the best model on validation (the file inference loads)
//   <output>.ckpt       the latest epoch with optimizer and trainer state (--resume)
//   <output>.curve.csv  one row per epoch (loss curve)
// Every file is written atomically after each epoch, so a killed run loses at most
// the epoch in progress and resumes from the checkpoint.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ssf/learned/network_config.h"

namespace ssf::learned {

struct TrainRequest {
  LearnedConfig config;
  std::vector<std::filesystem::path> train_data;  ///< EuRoC ASL folders with ground truth
  std::vector<std::filesystem::path> val_data;    ///< held-out folders (other seeds / worlds)
  std::filesystem::path output;                   ///< best model file
  std::optional<std::filesystem::path> resume;    ///< a <output>.ckpt from an earlier run
  /// A pretrained visual encoder (`ssf pretrain-flow`) to start from; ignored on resume
  /// (the checkpoint holds the weights).
  std::optional<std::filesystem::path> encoder;
  std::string device = "cpu";                     ///< cpu | cuda
  std::function<void(const std::string&)> log;    ///< one line per event (loading, epochs)
  std::function<void(std::size_t done, std::size_t total)> progress;  ///< training steps
};

struct EpochRecord {
  int epoch = 0;
  double train_loss = 0.0;
  double val_loss = 0.0;          ///< mean of the clean and degraded validation losses
  double val_t_err_m = 0.0;       ///< clean validation: mean per-frame |t_pred - t_gt| [m]
  double val_r_err_deg = 0.0;     ///< clean validation: mean per-frame |r_pred - r_gt| [deg]
  double val_deg_t_err_m = 0.0;   ///< validation under the augmentation preset [m]
  double val_deg_r_err_deg = 0.0; ///< [deg]
  double temperature = 0.0;       ///< Gumbel-softmax temperature used (hard)
  double seconds = 0.0;           ///< wall time of the epoch [s]
  double frames_per_minute = 0.0; ///< training frame pairs per minute
};

struct TrainResult {
  std::vector<EpochRecord> history;
  int best_epoch = -1;
  double best_val_loss = 0.0;
  double seconds = 0.0;           ///< wall time of this call [s]
  bool stopped_early = false;
  std::filesystem::path checkpoint;
  std::filesystem::path curve_csv;
};

/// Throws InputError for bad data, a mismatched resume checkpoint or an unavailable device.
TrainResult trainNetwork(const TrainRequest& request);

/// Header of the loss-curve CSV.
std::string curveCsvHeader();

}  // namespace ssf::learned
