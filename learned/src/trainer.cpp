// The training loop (Adam, MSE(t) + kappa MSE(r) with an optional Gaussian NLL,
// validation each epoch, early stopping, resume). See ssf/learned/training.h.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <random>
#include <sstream>

#include <torch/torch.h>

#include "checkpoint.h"
#include "encoder_checkpoint.h"
#include "learning_rate_schedule.h"
#include "network.h"
#include "preprocessing.h"
#include "ssf/datasets/atomic_output.h"
#include "ssf/degradations/degradation_config.h"
#include "ssf/core/input_error.h"
#include "ssf/learned/training.h"
#include "training_data.h"
#include "training_subset.h"
#include "torch_device.h"

namespace ssf::learned {
namespace {

using Clock = std::chrono::steady_clock;

struct Draw {
  std::size_t sequence = 0;
  std::size_t start = 0;
  bool degraded = false;
  bool mirrored = false;
};

struct BatchTensors {
  torch::Tensor images, imu, targets;
  torch::Tensor step_scale;  ///< [B, L, 2]: RMS translation and rotation step of each pair's sequence
};

BatchTensors toTensors(const Batch& batch, const NetworkConfig& network, const torch::Device& device) {
  const int64_t b = batch.batch, l = batch.length;
  const int64_t c = 2 * network.imageChannels(), h = network.visual.image_height, w = network.visual.image_width;
  const int64_t s = network.inertial.window_samples;
  BatchTensors t;
  t.images = torch::from_blob(const_cast<std::uint8_t*>(batch.images.data()), {b, l, c, h, w}, torch::kUInt8)
                 .to(torch::kFloat32)
                 .to(device);
  t.imu = torch::from_blob(const_cast<float*>(batch.imu.data()), {b, l, s, kImuChannels}, torch::kFloat32)
              .clone()
              .to(device);
  t.targets = torch::from_blob(const_cast<float*>(batch.targets.data()), {b, l, 6}, torch::kFloat32).clone().to(device);
  t.step_scale =
      torch::from_blob(const_cast<float*>(batch.step_scale.data()), {b, l, 2}, torch::kFloat32).clone().to(device);
  return t;
}

struct LossParts {
  torch::Tensor total;
  torch::Tensor pose_error;  ///< [B, L, 6] physical prediction - target (detached)
};

/// Squared residuals in the units of training.loss_scale: [B, L, 6].
torch::Tensor scaledSquaredResidual(SelectiveFusionNet& net, const Prediction& p, const BatchTensors& batch,
                                    const TrainingConfig& training) {
  if (training.loss_scale == "global") return (p.pose - net->normalizeTargets(batch.targets)).pow(2);
  const torch::Tensor residual = net->denormalizePose(p.pose) - batch.targets;
  if (training.loss_scale == "raw") return residual.pow(2);  // metres and radians (the authors' loss)
  const torch::Tensor scale = torch::cat({batch.step_scale.narrow(-1, 0, 1).expand({-1, -1, 3}),
                                          batch.step_scale.narrow(-1, 1, 1).expand({-1, -1, 3})},
                                         -1);
  return (residual / scale).pow(2);
}

LossParts computeLoss(SelectiveFusionNet& net, const Prediction& p, const BatchTensors& batch,
                      const TrainingConfig& training) {
  const torch::Tensor& targets = batch.targets;
  const torch::Tensor scaled = scaledSquaredResidual(net, p, batch, training);
  const torch::Tensor mse_t = scaled.narrow(-1, 0, 3).mean();
  const torch::Tensor mse_r = scaled.narrow(-1, 3, 3).mean();
  // The variance head lives in the network's normalized units whatever the loss scale.
  const torch::Tensor sq = (p.pose - net->normalizeTargets(targets)).pow(2);
  // Clamped so an early, wild variance head cannot blow the loss up.
  const torch::Tensor logvar = p.logvar.clamp(-12.0, 12.0);
  torch::Tensor total;
  if (training.loss == "nll") {
    total = 0.5 * (sq * torch::exp(-logvar) + logvar).mean();
  } else {
    const torch::Tensor nll = 0.5 * (sq.detach() * torch::exp(-logvar) + logvar).mean();
    total = mse_t + training.kappa * mse_r + training.nll_weight * nll;
  }
  return {total, (net->denormalizePose(p.pose) - targets).detach()};
}

struct Accumulator {
  double loss = 0.0, t_err = 0.0, r_err = 0.0;
  std::size_t batches = 0, pairs = 0;
  void add(double batch_loss, const torch::Tensor& pose_error) {
    loss += batch_loss;
    ++batches;
    const torch::Tensor e = pose_error.to(torch::kCPU).reshape({-1, 6});
    t_err += e.narrow(1, 0, 3).norm(2, 1).sum().item<double>();
    r_err += e.narrow(1, 3, 3).norm(2, 1).sum().item<double>();
    pairs += static_cast<std::size_t>(e.size(0));
  }
  double meanLoss() const { return batches ? loss / batches : 0.0; }
  double meanT() const { return pairs ? t_err / pairs : 0.0; }
  double meanRDeg() const { return pairs ? r_err / pairs * 180.0 / M_PI : 0.0; }
};

DegradationConfig augmentationConfig(const TrainingConfig& training, std::uint64_t seed) {
  DegradationConfig config = degradationPreset(training.augmentation);
  config.seed = seed;
  return config;
}

std::string curveRow(const EpochRecord& r) {
  std::ostringstream out;
  out.precision(8);
  out << r.epoch << "," << r.train_loss << "," << r.val_loss << "," << r.val_t_err_m << "," << r.val_r_err_deg << ","
      << r.val_deg_t_err_m << "," << r.val_deg_r_err_deg << "," << r.temperature << "," << r.seconds << ","
      << r.frames_per_minute;
  return out.str();
}

EpochRecord parseCurveRow(const std::string& line) {
  EpochRecord r;
  std::stringstream in(line);
  std::string cell;
  std::vector<double> v;
  while (std::getline(in, cell, ',')) v.push_back(std::stod(cell));
  if (v.size() != 10) throw std::runtime_error("bad curve row");
  r.epoch = static_cast<int>(v[0]);
  r.train_loss = v[1];
  r.val_loss = v[2];
  r.val_t_err_m = v[3];
  r.val_r_err_deg = v[4];
  r.val_deg_t_err_m = v[5];
  r.val_deg_r_err_deg = v[6];
  r.temperature = v[7];
  r.seconds = v[8];
  r.frames_per_minute = v[9];
  return r;
}

void writeCurve(const std::filesystem::path& path, const std::vector<EpochRecord>& history) {
  writeFileAtomically(path, [&history](std::ostream& out) {
    out << curveCsvHeader() << "\n";
    for (const EpochRecord& r : history) out << curveRow(r) << "\n";
  });
}

std::vector<std::unique_ptr<TrainingSequence>> loadSequences(const std::vector<std::filesystem::path>& paths,
                                                             const LearnedConfig& config,
                                                             const std::function<void(const std::string&)>& log) {
  std::vector<std::unique_ptr<TrainingSequence>> sequences;
  for (const auto& path : paths) {
    const auto start = Clock::now();
    sequences.push_back(
        std::make_unique<TrainingSequence>(path, config.network, config.training.max_frames_per_sequence));
    if (log) {
      std::ostringstream line;
      line << "loaded " << path.string() << ": " << sequences.back()->frameCount() << " frames in "
           << std::chrono::duration<double>(Clock::now() - start).count() << " s";
      log(line.str());
    }
  }
  return sequences;
}

/// Output scale = RMS, mean 0: an untrained network then predicts "no motion" for every
/// rig. With the training set's mean (a car's forward step) as the starting answer, a MAV
/// pair's first residuals are 10-30 of its own steps, and under the per-sequence scale
/// those first gradients fill Adam's second moment for thousands of steps: training
/// stalled at "no motion" (learned/models/README.md).
void centreTargetsAtZero(Normalization& n) {
  for (std::size_t c = 0; c < n.target_mean.size(); ++c) {
    n.target_std[c] = std::sqrt(n.target_std[c] * n.target_std[c] + n.target_mean[c] * n.target_mean[c]);
    n.target_mean[c] = 0.0F;
  }
}

/// training.loss_scale "sequence": each sequence's RMS step, floored at step_scale_floor
/// times the training set's RMS step (validation uses the training set's floor).
void floorLossScales(const std::vector<std::unique_ptr<TrainingSequence>>& train_set,
                     const std::vector<std::unique_ptr<TrainingSequence>>& val_set, const TrainingConfig& training,
                     const std::function<void(const std::string&)>& log) {
  double sq_t = 0.0, sq_r = 0.0, pairs = 0.0;
  for (const auto& s : train_set) {
    const double n = static_cast<double>(s->validPairCount());
    sq_t += n * s->stepScale()[0] * s->stepScale()[0];
    sq_r += n * s->stepScale()[1] * s->stepScale()[1];
    pairs += n;
  }
  if (pairs == 0.0) return;
  const std::array<float, 2> floor = {static_cast<float>(training.step_scale_floor * std::sqrt(sq_t / pairs)),
                                      static_cast<float>(training.step_scale_floor * std::sqrt(sq_r / pairs))};
  for (const auto* set : {&train_set, &val_set}) {
    for (const auto& s : *set) {
      s->setLossScale({std::max(floor[0], s->stepScale()[0]), std::max(floor[1], s->stepScale()[1])});
    }
  }
  std::ostringstream line;
  line << "loss scale floor: " << floor[0] << " m, " << floor[1] * 180.0 / M_PI << " deg";
  if (log) log(line.str());
}

/// Validation loss and errors over non-overlapping subsequences, clean or degraded (fixed seed).
Accumulator validate(SelectiveFusionNet& net, const std::vector<std::unique_ptr<TrainingSequence>>& sequences,
                     const LearnedConfig& config, double temperature, bool degraded, const torch::Device& device) {
  torch::NoGradGuard no_grad;
  net->eval();
  const TrainingConfig& training = config.training;
  Accumulator acc;
  for (std::size_t s = 0; s < sequences.size(); ++s) {
    std::unique_ptr<DegradedSequence> view;
    if (degraded) view = sequences[s]->degradedView(augmentationConfig(training, 7919 + s));
    const std::vector<std::size_t> starts =
        sequences[s]->subsequenceStarts(training.sequence_length, training.sequence_length);
    for (std::size_t i = 0; i < starts.size(); i += training.batch_size) {
      Batch batch;
      batch.length = training.sequence_length;
      for (std::size_t j = i; j < std::min(starts.size(), i + training.batch_size); ++j) {
        sequences[s]->appendSubsequence(starts[j], training.sequence_length, view.get(), false, batch);
        ++batch.batch;
      }
      const BatchTensors t = toTensors(batch, config.network, device);
      const Prediction p = net->forward(t.images, t.imu, temperature, MaskMode::kDeterministic);
      const LossParts loss = computeLoss(net, p, t, training);
      acc.add(loss.total.item<double>(), loss.pose_error);
    }
  }
  return acc;
}

}  // namespace

std::string curveCsvHeader() {
  return "epoch,train_loss,val_loss,val_t_err_m,val_r_err_deg,val_degraded_t_err_m,val_degraded_r_err_deg,"
         "temperature,seconds,frames_per_minute";
}

TrainResult trainNetwork(const TrainRequest& request) {
  const auto call_start = Clock::now();
  LearnedConfig config = request.config;
  validateLearnedConfig(config);
  const TrainingConfig& training = config.training;
  if (request.train_data.empty()) throw InputError("command line", 0, "--data", "no training data given");
  if (request.val_data.empty()) throw InputError("command line", 0, "--val", "no validation data given");
  const torch::Device device = torchDevice(request.device);
  torch::set_num_threads(training.threads);
  torch::manual_seed(training.seed);
  auto log = [&request](const std::string& line) {
    if (request.log) request.log(line);
  };

  // Read (format, checksum) before the slow data loading; shapes are checked on the network.
  std::optional<PretrainedEncoder> pretrained;
  if (request.encoder && !request.resume) pretrained = loadEncoderFile(*request.encoder);
  if (request.encoder && request.resume) log("--encoder ignored: resuming from the checkpoint's weights");

  auto train_set = loadSequences(request.train_data, config, log);
  auto val_set = loadSequences(request.val_data, config, log);
  if (training.loss_scale == "sequence") floorLossScales(train_set, val_set, training, log);

  SelectiveFusionNet net(config.network);
  std::vector<EpochRecord> history;
  int first_epoch = 0, best_epoch = -1, bad_epochs = 0;
  double best_val = std::numeric_limits<double>::infinity();
  torch::optim::Adam optimizer(net->parameters(),
                               torch::optim::AdamOptions(training.learning_rate).weight_decay(training.weight_decay));
  if (request.resume) {
    LoadedModel loaded = loadModel(*request.resume, [&](torch::serialize::InputArchive& archive) {
      torch::serialize::InputArchive optimizer_archive;
      c10::IValue value;
      if (!archive.try_read("optimizer", optimizer_archive) || !archive.try_read("trainer_state", value) ||
          !value.isString()) {
        throw InputError(request.resume->string(), 0, "optimizer", "is a model, not a training checkpoint (.ckpt)");
      }
      optimizer.load(optimizer_archive);
      std::stringstream state(value.toStringRef());
      state >> first_epoch >> best_epoch >> best_val >> bad_epochs;
      std::string line;
      std::getline(state, line);
      while (std::getline(state, line)) {
        if (!line.empty()) history.push_back(parseCurveRow(line));
      }
    });
    if (toYaml(LearnedConfig{loaded.config.network, {}}) != toYaml(LearnedConfig{config.network, {}})) {
      throw InputError(request.resume->string(), 0, "network",
                       "the checkpoint's network config differs from --config's");
    }
    // The optimizer holds references to the parameters it was built with: copy into them.
    torch::NoGradGuard no_grad;
    auto dst = net->named_parameters();
    for (const auto& p : loaded.net->named_parameters()) dst[p.key()].copy_(p.value());
    auto dst_buffers = net->named_buffers();
    for (const auto& b : loaded.net->named_buffers()) dst_buffers[b.key()].copy_(b.value());
    log("resumed from " + request.resume->string() + " at epoch " + std::to_string(first_epoch));
  } else {
    Normalization n = computeNormalization(train_set);
    if (training.loss_scale != "global") centreTargetsAtZero(n);
    auto vec = [](const auto& a) { return torch::tensor(std::vector<float>(a.begin(), a.end())); };
    net->setNormalization(vec(n.imu_mean), vec(n.imu_std), vec(n.target_mean), vec(n.target_std));
    std::ostringstream line;
    line << "target std (t m, r rad):";
    for (float v : n.target_std) line << " " << v;
    log(line.str());
    if (pretrained) {
      initializeVisualEncoder(net, *pretrained, request.encoder->string());
      log("visual encoder from " + request.encoder->string() + " (" + pretrained->summary + ")");
    }
  }
  net->to(device);

  const std::filesystem::path checkpoint = request.output.string() + ".ckpt";
  const std::filesystem::path curve = request.output.string() + ".curve.csv";
  std::vector<std::vector<std::size_t>> starts;
  for (const auto& s : train_set) starts.push_back(s->subsequenceStarts(training.sequence_length, training.stride));
  if (training.max_train_pairs > 0) {
    keepRandomSubset(starts, static_cast<std::size_t>(training.max_train_pairs), training.sequence_length,
                     training.seed);
  }
  std::size_t pairs_per_epoch = 0;
  for (const auto& s : starts) pairs_per_epoch += s.size() * training.sequence_length;
  log("training on " + std::to_string(pairs_per_epoch) + " frame pairs per epoch");
  if (pairs_per_epoch == 0) throw InputError("command line", 0, "--data", "no subsequence of the training data has ground truth");
  const std::size_t steps_per_epoch = (pairs_per_epoch / training.sequence_length + training.batch_size - 1) / training.batch_size;
  const std::size_t total_steps = steps_per_epoch * static_cast<std::size_t>(std::max(0, training.epochs - first_epoch));
  std::size_t steps_done = 0;
  bool stopped_early = false;
  // The schedule runs over every epoch of the run, resumed or not.
  const std::size_t schedule_steps = steps_per_epoch * static_cast<std::size_t>(std::max(0, training.epochs));
  auto setLearningRate = [&optimizer](double rate) {
    for (auto& group : optimizer.param_groups()) static_cast<torch::optim::AdamOptions&>(group.options()).lr(rate);
  };

  for (int epoch = first_epoch; epoch < training.epochs; ++epoch) {
    const auto epoch_start = Clock::now();
    // Seeds derive from (seed, epoch) so a resumed run draws what the uninterrupted one would.
    torch::manual_seed(training.seed * 1000003ull + static_cast<std::uint64_t>(epoch));
    std::mt19937_64 rng(training.seed * 7919ull + static_cast<std::uint64_t>(epoch));
    const double temperature = gumbelTemperature(config.network.fusion, epoch);
    std::vector<std::unique_ptr<DegradedSequence>> views(train_set.size());
    const bool augment = training.augmentation != "none" && training.augment_probability > 0.0;
    if (augment) {
      for (std::size_t s = 0; s < train_set.size(); ++s) {
        views[s] = train_set[s]->degradedView(
            augmentationConfig(training, training.seed * 104729ull + static_cast<std::uint64_t>(epoch) * 131ull + s));
      }
    }
    std::vector<Draw> draws;
    std::bernoulli_distribution degrade(augment ? training.augment_probability : 0.0);
    for (std::size_t s = 0; s < train_set.size(); ++s) {
      for (std::size_t k0 : starts[s]) draws.push_back({s, k0, degrade(rng)});
    }
    // Drawn only when asked for, so runs without mirroring draw what they did before it existed.
    if (training.mirror_probability > 0.0) {
      std::bernoulli_distribution mirror(training.mirror_probability);
      for (Draw& d : draws) d.mirrored = mirror(rng);
    }
    std::shuffle(draws.begin(), draws.end(), rng);

    net->train();
    Accumulator train_acc;
    for (std::size_t i = 0; i < draws.size(); i += training.batch_size) {
      Batch batch;
      batch.length = training.sequence_length;
      for (std::size_t j = i; j < std::min(draws.size(), i + training.batch_size); ++j) {
        const Draw& d = draws[j];
        train_set[d.sequence]->appendSubsequence(d.start, training.sequence_length,
                                                 d.degraded ? views[d.sequence].get() : nullptr, d.mirrored, batch);
        ++batch.batch;
      }
      const BatchTensors t = toTensors(batch, config.network, device);
      const std::size_t step = static_cast<std::size_t>(epoch) * steps_per_epoch + i / training.batch_size;
      setLearningRate(learningRateAt(training, step, schedule_steps));
      optimizer.zero_grad();
      const Prediction p = net->forward(t.images, t.imu, temperature, MaskMode::kStochastic);
      const LossParts loss = computeLoss(net, p, t, training);
      loss.total.backward();
      if (training.grad_clip > 0) torch::nn::utils::clip_grad_norm_(net->parameters(), training.grad_clip);
      optimizer.step();
      train_acc.add(loss.total.item<double>(), loss.pose_error);
      ++steps_done;
      if (request.progress) request.progress(steps_done, total_steps);
    }

    const double train_seconds = std::chrono::duration<double>(Clock::now() - epoch_start).count();
    const Accumulator clean = validate(net, val_set, config, temperature, false, device);
    const Accumulator degraded =
        training.augmentation == "none" ? clean : validate(net, val_set, config, temperature, true, device);
    EpochRecord record;
    record.epoch = epoch;
    record.train_loss = train_acc.meanLoss();
    record.val_loss = 0.5 * (clean.meanLoss() + degraded.meanLoss());
    record.val_t_err_m = clean.meanT();
    record.val_r_err_deg = clean.meanRDeg();
    record.val_deg_t_err_m = degraded.meanT();
    record.val_deg_r_err_deg = degraded.meanRDeg();
    record.temperature = temperature;
    record.seconds = std::chrono::duration<double>(Clock::now() - epoch_start).count();
    record.frames_per_minute = train_seconds > 0 ? 60.0 * static_cast<double>(train_acc.pairs) / train_seconds : 0.0;
    history.push_back(record);

    if (record.val_loss < best_val) {
      best_val = record.val_loss;
      best_epoch = epoch;
      bad_epochs = 0;
      saveModel(request.output, config, net);
    } else {
      ++bad_epochs;
    }
    std::ostringstream state;
    state.precision(17);
    state << (epoch + 1) << " " << best_epoch << " " << best_val << " " << bad_epochs << "\n";
    for (const EpochRecord& r : history) state << curveRow(r) << "\n";
    saveModel(checkpoint, config, net, [&](torch::serialize::OutputArchive& archive) {
      torch::serialize::OutputArchive optimizer_archive;
      optimizer.save(optimizer_archive);
      archive.write("optimizer", optimizer_archive);
      archive.write("trainer_state", c10::IValue(state.str()));
    });
    writeCurve(curve, history);
    std::ostringstream line;
    line.precision(4);
    line << "epoch " << epoch << ": train " << record.train_loss << "  val " << record.val_loss << "  clean t "
         << record.val_t_err_m << " m r " << record.val_r_err_deg << " deg  degraded t " << record.val_deg_t_err_m
         << " m r " << record.val_deg_r_err_deg << " deg  tau " << temperature << "  " << record.seconds << " s  "
         << static_cast<long>(record.frames_per_minute) << " pairs/min" << (best_epoch == epoch ? "  (best)" : "");
    log(line.str());
    if (bad_epochs >= training.patience) {
      stopped_early = true;
      log("early stop: no validation improvement for " + std::to_string(bad_epochs) + " epochs");
      break;
    }
  }

  TrainResult result;
  result.history = history;
  result.best_epoch = best_epoch;
  result.best_val_loss = best_val;
  result.seconds = std::chrono::duration<double>(Clock::now() - call_start).count();
  result.stopped_early = stopped_early;
  result.checkpoint = checkpoint;
  result.curve_csv = curve;
  return result;
}

}  // namespace ssf::learned
