#pragma once
// Configuration of the selective-fusion network (Chen et al., CVPR 2019; DESIGN §4)
// and of its training, as one YAML file (config/network/default.yaml, paper.yaml).
// Torch-free so the CLI and describeModel() can show it without parsing torch headers.
//
// YAML form: two sections, `network:` (architecture; stored inside every model file)
// and `training:` (how it was trained; also stored, for reproducibility). Unknown keys,
// wrong types and out-of-range values are InputError naming file, line and key.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace ssf::learned {

/// How visual and inertial features are combined (paper §3.2).
enum class FusionVariant {
  kVisionOnly,  ///< "vo": DeepVO-like, no inertial branch
  kDirect,      ///< "direct": z = [a_V; a_I]
  kSoft,        ///< "soft": z = [a_V; a_I] * sigmoid(FC(.))
  kHard,        ///< "hard": z = [a_V; a_I] * Gumbel-softmax straight-through sample
};

std::string toString(FusionVariant variant);
/// Accepts vo | direct | soft | hard.
std::optional<FusionVariant> fusionVariantFromString(const std::string& name);

/// FlowNetS conv1..conv6 on two stacked frames, then FC -> feature_size.
struct VisualEncoderConfig {
  int image_width = 128;             ///< network input width [px] (images are resized to it)
  int image_height = 64;             ///< network input height [px]; both multiples of 64
  bool color = false;                ///< RGB input (3 channels per frame) instead of gray
  double channel_multiplier = 0.25;  ///< scales FlowNetS' widths (64 .. 1024); 1 = paper
  int feature_size = 128;            ///< visual feature a_V length (paper 256)
};

/// FC per IMU sample -> BiLSTM -> final hidden states of both directions.
struct InertialEncoderConfig {
  int window_samples = 10;  ///< IMU window resampled to this many samples (100 Hz and 200 Hz fit one model)
  int fc_size = 64;         ///< per-sample FC width (paper 128)
  int hidden_size = 64;     ///< BiLSTM hidden size per direction (paper 128): a_I has 2x this length
  int layers = 2;           ///< BiLSTM layers
  double dropout = 0.2;     ///< between LSTM layers [0, 1)
};

struct FusionConfig {
  FusionVariant variant = FusionVariant::kSoft;
  double temperature_start = 1.0;  ///< Gumbel-softmax temperature at epoch 0 (hard only)
  double temperature_end = 0.5;    ///< reached at anneal_epochs and kept (official code: 1.0 -> 0.5)
  int anneal_epochs = 10;          ///< epochs of linear annealing
};

struct RegressorConfig {
  int hidden_size = 128;       ///< LSTM hidden size (paper 512)
  int layers = 2;
  bool bidirectional = false;  ///< false: causal, streams with a carried hidden state
  double dropout = 0.2;        ///< between LSTM layers [0, 1)
  /// Streaming inference of a unidirectional regressor: "carry" (one LSTM step per frame,
  /// hidden state carried) or "window" (re-run over the last `window` frames, as in
  /// training). A bidirectional regressor always uses the window.
  std::string streaming = "carry";
  int window = 8;              ///< frames of the inference window [frames]
};

struct NetworkConfig {
  /// The frame of the IMU input and pose output (learned/src/network_frame.h): "camera"
  /// (z forward on every rig) or "body" (the body / IMU axes; what a model file without
  /// the key was trained in).
  std::string frame = "body";
  VisualEncoderConfig visual;
  InertialEncoderConfig inertial;
  FusionConfig fusion;
  RegressorConfig regressor;

  int imageChannels() const { return visual.color ? 3 : 1; }
  bool hasInertial() const { return fusion.variant != FusionVariant::kVisionOnly; }
};

struct TrainingConfig {
  int sequence_length = 8;      ///< frame pairs per training subsequence
  int stride = 4;               ///< [frames] between subsequence starts
  int batch_size = 8;           ///< subsequences per step
  int epochs = 20;              ///< maximum epochs
  int patience = 5;             ///< early stopping: epochs without validation improvement
  double learning_rate = 1e-3;  ///< Adam (the starting rate under a schedule)
  std::string lr_schedule = "constant";  ///< constant | cosine (decays to learning_rate_final at the last step)
  double learning_rate_final = 1e-5;     ///< cosine: rate at the last step of the run
  double weight_decay = 0.0;    ///< Adam L2
  double grad_clip = 5.0;       ///< gradient norm clip; 0 = off
  /// Loss on normalized targets: MSE(t) + kappa * MSE(r). With targets scaled to unit
  /// variance per component, kappa = 1 weighs them equally (the paper's kappa = 100 is
  /// for raw metres vs radians).
  double kappa = 1.0;
  /// What a unit of residual is: "global" divides by the training set's target std per
  /// component (the car's forward speed then sets the scale of every rig's forward axis);
  /// "sequence" divides translation and rotation residuals by the RMS step of the
  /// sequence the pair comes from, so a MAV's centimetre steps weigh as much as a car's
  /// metre steps (learned/models/README.md); "raw": metres and radians as they are, the
  /// loss of Chen et al. (with their kappa = 100; config/network/paper.yaml).
  std::string loss_scale = "global";
  /// "sequence": no sequence's scale goes below this fraction of the training set's RMS
  /// step, so the small-step rigs weigh at most 1 / floor^2 times more per metre; 0 = every
  /// sequence at its own scale (the shipped recipe).
  double step_scale_floor = 0.0;
  /// "mse": MSE as above, plus nll_weight * Gaussian NLL of the log-variance head on
  /// the detached residuals (the head learns the variance without pulling the mean);
  /// "nll": the full Gaussian NLL trains mean and variance together.
  std::string loss = "mse";
  double nll_weight = 0.1;
  std::uint64_t seed = 1;              ///< torch::manual_seed, shuffling, augmentation
  std::string augmentation = "all";    ///< degradation preset: none | vision | all
  double augment_probability = 0.5;    ///< chance a subsequence is drawn from a degraded view [0, 1]
  /// Chance a subsequence is drawn left-right mirrored (flipped images, mirrored target
  /// and IMU; learned/src/mirror_augmentation.h) [0, 1]; 0 = never.
  double mirror_probability = 0.0;
  int threads = 2;                     ///< torch intra-op threads
  int max_frames_per_sequence = 0;     ///< 0 = all frames; else the first N frames of each sequence
  /// 0 = every training subsequence; else a seeded random subset of about N distinct
  /// frame pairs, drawn evenly over all sequences. Subsets are nested: a smaller N keeps
  /// a prefix of the same draw (learning curves, learned/README.md).
  int max_train_pairs = 0;
};

struct LearnedConfig {
  NetworkConfig network;
  TrainingConfig training;
};

/// Throws InputError naming file, line and key. A file may start from another one with a
/// top-level `base: other.yaml` (relative to the file): its keys then override the base's,
/// so a variant's config states only what differs (config/network/vo.yaml).
LearnedConfig loadLearnedConfig(const std::filesystem::path& path);
/// Keys override `start` (the built-in defaults when omitted); `base` is for files only.
LearnedConfig parseLearnedConfig(const std::string& yaml_text, const std::string& source_name,
                                 const LearnedConfig& start = {});
/// Range and consistency checks for a config built in code.
void validateLearnedConfig(const LearnedConfig& config, const std::string& source_name = "config");
/// The YAML form parseLearnedConfig reads.
std::string toYaml(const LearnedConfig& config);

}  // namespace ssf::learned
