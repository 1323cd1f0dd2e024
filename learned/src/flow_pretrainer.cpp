// The flow-pretraining loop (Adam, FlowNetS multi-scale EPE, validation EPE each epoch,
// best encoder kept). See ssf/learned/flow_pretraining.h.
#include <algorithm>
#include <chrono>
#include <limits>
#include <random>
#include <sstream>

#include <torch/torch.h>

#include "encoder_checkpoint.h"
#include "flow_data.h"
#include "flow_decoder.h"
#include "flow_loss.h"
#include "network.h"
#include "ssf/datasets/atomic_output.h"
#include "ssf/core/input_error.h"
#include "ssf/learned/flow_pretraining.h"
#include "torch_device.h"

namespace ssf::learned {
namespace {

using Clock = std::chrono::steady_clock;

struct FlowTensors {
  torch::Tensor images, flow, known;
};

FlowTensors toTensors(const FlowBatch& batch, const VisualEncoderConfig& visual, const torch::Device& device) {
  const int64_t n = batch.count, h = visual.image_height, w = visual.image_width;
  const int64_t c = 2 * (visual.color ? 3 : 1);
  FlowTensors t;
  // Normalized as SelectiveFusionNetImpl::encodePairs does, so the features transfer.
  t.images = torch::from_blob(const_cast<std::uint8_t*>(batch.images.data()), {n, c, h, w}, torch::kUInt8)
                 .to(torch::kFloat32)
                 .to(device) /
                 255.0 -
             0.5;
  t.flow = torch::from_blob(const_cast<float*>(batch.flow.data()), {n, 2, h, w}, torch::kFloat32).clone().to(device);
  t.known = torch::from_blob(const_cast<float*>(batch.known.data()), {n, 1, h, w}, torch::kFloat32).clone().to(device);
  return t;
}

std::vector<std::unique_ptr<FlowSequence>> loadFlowSequences(const std::vector<std::filesystem::path>& paths,
                                                             const VisualEncoderConfig& visual,
                                                             const std::function<void(const std::string&)>& log) {
  std::vector<std::unique_ptr<FlowSequence>> sequences;
  for (const auto& path : paths) {
    const auto start = Clock::now();
    sequences.push_back(std::make_unique<FlowSequence>(path, visual));
    if (log) {
      std::ostringstream line;
      line << "loaded " << path.string() << ": " << sequences.back()->pairCount() << " flow pairs in "
           << std::chrono::duration<double>(Clock::now() - start).count() << " s";
      log(line.str());
    }
  }
  return sequences;
}

struct PairRef {
  std::size_t sequence = 0;
  std::size_t pair = 0;
  bool mirror = false;
};

std::string curveRow(const FlowEpochRecord& r) {
  std::ostringstream out;
  out.precision(8);
  out << r.epoch << "," << r.train_loss << "," << r.train_epe_px << "," << r.val_epe_px << "," << r.seconds << ","
      << r.pairs_per_minute;
  return out.str();
}

/// Full-resolution EPE [px] over every known validation pixel.
double validate(FlowNetSEncoder& encoder, FlowNetSDecoder& decoder,
                const std::vector<std::unique_ptr<FlowSequence>>& sequences, const VisualEncoderConfig& visual,
                int batch_pairs, const torch::Device& device) {
  torch::NoGradGuard no_grad;
  encoder->eval();
  decoder->eval();
  double sum = 0.0, count = 0.0;
  for (const auto& s : sequences) {
    for (std::size_t i = 0; i < s->pairCount(); i += batch_pairs) {
      FlowBatch batch;
      for (std::size_t j = i; j < std::min(s->pairCount(), i + batch_pairs); ++j) s->appendPair(j, false, batch);
      const FlowTensors t = toTensors(batch, visual, device);
      const auto predictions = decoder->forward(encoder->pyramid(t.images));
      const auto [batch_sum, batch_count] =
          epeSum(fullResolutionFlow(predictions.front(), visual.image_height, visual.image_width), t.flow, t.known);
      sum += batch_sum;
      count += batch_count;
    }
  }
  return count > 0 ? sum / count : 0.0;
}

}  // namespace

std::string flowCurveCsvHeader() { return "epoch,train_loss,train_epe_px,val_epe_px,seconds,pairs_per_minute"; }

FlowPretrainResult pretrainEncoderOnFlow(const FlowPretrainRequest& request) {
  const auto call_start = Clock::now();
  const LearnedConfig& config = request.config;
  validateLearnedConfig(config);
  const TrainingConfig& training = config.training;
  const VisualEncoderConfig& visual = config.network.visual;
  if (request.train_data.empty()) throw InputError("command line", 0, "--data", "no training data given");
  if (request.val_data.empty()) throw InputError("command line", 0, "--val", "no validation data given");
  if (request.batch_pairs < 1) throw InputError("command line", 0, "--batch", "must be at least 1");
  const torch::Device device = torchDevice(request.device);
  torch::set_num_threads(training.threads);
  torch::manual_seed(training.seed);
  auto log = [&request](const std::string& line) {
    if (request.log) request.log(line);
  };

  const auto train_set = loadFlowSequences(request.train_data, visual, log);
  const auto val_set = loadFlowSequences(request.val_data, visual, log);
  FlowPretrainResult result;
  double magnitude = 0.0, known = 0.0;
  for (const auto& s : val_set) {
    const auto [m, k] = s->flowMagnitudeSum();
    magnitude += m;
    known += k;
    result.val_pairs += s->pairCount();
  }
  result.val_zero_flow_epe_px = known > 0 ? magnitude / known : 0.0;
  std::vector<PairRef> pairs;
  for (std::size_t s = 0; s < train_set.size(); ++s) {
    for (std::size_t i = 0; i < train_set[s]->pairCount(); ++i) pairs.push_back({s, i, false});
  }
  result.train_pairs = pairs.size();
  {
    std::ostringstream line;
    line << result.train_pairs << " training pairs, " << result.val_pairs
         << " validation pairs; validation EPE of zero flow " << result.val_zero_flow_epe_px << " px";
    log(line.str());
  }

  FlowNetSEncoder encoder(visual);
  FlowNetSDecoder decoder(encoder->channels(), visual.channel_multiplier);
  encoder->to(device);
  decoder->to(device);
  std::vector<torch::Tensor> parameters = encoder->parameters();
  for (const auto& p : decoder->parameters()) parameters.push_back(p);
  torch::optim::Adam optimizer(parameters,
                               torch::optim::AdamOptions(training.learning_rate).weight_decay(training.weight_decay));

  const std::filesystem::path curve = request.output.string() + ".curve.csv";
  const std::size_t steps_per_epoch = (pairs.size() + request.batch_pairs - 1) / request.batch_pairs;
  const std::size_t total_steps = steps_per_epoch * static_cast<std::size_t>(training.epochs);
  std::size_t steps_done = 0;
  double best = std::numeric_limits<double>::infinity();

  for (int epoch = 0; epoch < training.epochs; ++epoch) {
    const auto epoch_start = Clock::now();
    torch::manual_seed(training.seed * 1000003ull + static_cast<std::uint64_t>(epoch));
    std::mt19937_64 rng(training.seed * 7919ull + static_cast<std::uint64_t>(epoch));
    std::bernoulli_distribution mirror(request.mirror_augmentation ? 0.5 : 0.0);
    for (PairRef& p : pairs) p.mirror = mirror(rng);
    std::shuffle(pairs.begin(), pairs.end(), rng);

    encoder->train();
    decoder->train();
    double loss_sum = 0.0, epe_sum = 0.0, epe_count = 0.0;
    std::size_t batches = 0;
    for (std::size_t i = 0; i < pairs.size(); i += request.batch_pairs) {
      FlowBatch batch;
      for (std::size_t j = i; j < std::min(pairs.size(), i + request.batch_pairs); ++j) {
        train_set[pairs[j].sequence]->appendPair(pairs[j].pair, pairs[j].mirror, batch);
      }
      const FlowTensors t = toTensors(batch, visual, device);
      optimizer.zero_grad();
      const auto predictions = decoder->forward(encoder->pyramid(t.images));
      const torch::Tensor loss = multiscaleEpeLoss(predictions, t.flow, t.known);
      loss.backward();
      if (training.grad_clip > 0) torch::nn::utils::clip_grad_norm_(parameters, training.grad_clip);
      optimizer.step();
      loss_sum += loss.item<double>();
      ++batches;
      {
        torch::NoGradGuard no_grad;
        const auto [s, c] = epeSum(
            fullResolutionFlow(predictions.front().detach(), visual.image_height, visual.image_width), t.flow, t.known);
        epe_sum += s;
        epe_count += c;
      }
      ++steps_done;
      if (request.progress) request.progress(steps_done, total_steps);
    }
    const double train_seconds = std::chrono::duration<double>(Clock::now() - epoch_start).count();

    FlowEpochRecord record;
    record.epoch = epoch;
    record.train_loss = batches ? loss_sum / batches : 0.0;
    record.train_epe_px = epe_count > 0 ? epe_sum / epe_count : 0.0;
    record.val_epe_px = validate(encoder, decoder, val_set, visual, request.batch_pairs, device);
    record.seconds = std::chrono::duration<double>(Clock::now() - epoch_start).count();
    record.pairs_per_minute = train_seconds > 0 ? 60.0 * static_cast<double>(pairs.size()) / train_seconds : 0.0;
    result.history.push_back(record);
    const bool improved = record.val_epe_px < best;
    if (improved) {
      best = record.val_epe_px;
      result.best_epoch = epoch;
      std::ostringstream summary;
      summary << "flow pretraining: " << result.train_pairs << " pairs, epoch " << epoch << " of " << training.epochs
              << ", seed " << training.seed << ", validation EPE " << record.val_epe_px << " px (zero flow "
              << result.val_zero_flow_epe_px << " px)";
      encoder->to(torch::kCPU);
      saveEncoder(request.output, config, encoder, summary.str());
      encoder->to(device);
    }
    writeFileAtomically(curve, [&result](std::ostream& out) {
      out << flowCurveCsvHeader() << "\n";
      for (const FlowEpochRecord& r : result.history) out << curveRow(r) << "\n";
    });
    std::ostringstream line;
    line.precision(4);
    line << "epoch " << epoch << ": train loss " << record.train_loss << "  train EPE " << record.train_epe_px
         << " px  val EPE " << record.val_epe_px << " px  " << record.seconds << " s  "
         << static_cast<long>(record.pairs_per_minute) << " pairs/min" << (improved ? "  (best)" : "");
    log(line.str());
  }

  result.best_val_epe_px = best;
  result.seconds = std::chrono::duration<double>(Clock::now() - call_start).count();
  result.curve_csv = curve;
  return result;
}

}  // namespace ssf::learned
