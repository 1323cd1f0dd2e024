#pragma once
// The selective-fusion network (Chen et al., CVPR 2019; DESIGN §4) as libtorch modules.
// Private to learned/: nothing outside this folder sees torch.
//
// Shapes (N = pairs, B = subsequences, L = pairs per subsequence, C = 1 gray / 3 RGB):
//   images [B, L, 2C, H, W] float 0..255 (previous frame's channels first)
//   imu    [B, L, S, 7]     raw gyro, accel, window length (preprocessing.h)
//   output [B, L, 6] normalized [t; r], log-variance [B, L, 6] (normalized units),
//   mask   [B, L, D] the fusion mask over [a_V; a_I] (ones for vo / direct).
#include <optional>
#include <tuple>
#include <vector>

#include <torch/torch.h>

#include "ssf/learned/network_config.h"

namespace ssf::learned {

/// FlowNetS conv1..conv6 (7x7 s2 64, 5x5 s2 128, 5x5 s2 256, 3x3 256, 3x3 s2 512,
/// 3x3 512, 3x3 s2 512, 3x3 512, 3x3 s2 1024; LeakyReLU 0.1), widths scaled by
/// channel_multiplier, then FC -> feature_size.
class FlowNetSEncoderImpl : public torch::nn::Module {
 public:
  explicit FlowNetSEncoderImpl(const VisualEncoderConfig& config);
  /// Outputs of conv1, conv2, conv3_1, conv4_1, conv5_1, conv6 (strides 2..64): the
  /// feature pyramid a FlowNetS flow decoder refines (kept separate for flow pretraining).
  std::vector<torch::Tensor> pyramid(const torch::Tensor& pair);
  /// [N, 2C, H, W] normalized pixels -> [N, feature_size].
  torch::Tensor forward(const torch::Tensor& pair);
  std::vector<int> channels() const { return channels_; }

 private:
  std::vector<torch::nn::Conv2d> convs_;
  std::vector<int> channels_;
  torch::nn::Linear fc_{nullptr};
};
TORCH_MODULE(FlowNetSEncoder);

/// FC per IMU sample -> BiLSTM; the last layer's final hidden states of both directions.
class InertialEncoderImpl : public torch::nn::Module {
 public:
  explicit InertialEncoderImpl(const InertialEncoderConfig& config);
  /// [N, S, 7] normalized -> [N, 2 hidden].
  torch::Tensor forward(const torch::Tensor& imu);
  int featureSize() const { return 2 * hidden_; }

 private:
  torch::nn::Linear fc_{nullptr};
  torch::nn::LSTM lstm_{nullptr};
  int hidden_ = 0;
};
TORCH_MODULE(InertialEncoder);

/// How masks are drawn: Gumbel noise (training), deterministic argmax (test), or
/// Gumbel noise at test time too (the official code's random test runs).
enum class MaskMode { kStochastic, kDeterministic };

class FusionImpl : public torch::nn::Module {
 public:
  FusionImpl(const FusionConfig& config, int visual_size, int inertial_size);
  /// Returns (z, mask); a_inertial undefined for vision-only.
  std::tuple<torch::Tensor, torch::Tensor> forward(const torch::Tensor& a_visual, const torch::Tensor& a_inertial,
                                                   double temperature, MaskMode mode);
  int outputSize() const { return output_size_; }

 private:
  FusionVariant variant_;
  int output_size_ = 0;
  torch::nn::Linear fc_{nullptr};
};
TORCH_MODULE(Fusion);

/// Gumbel-softmax over the last axis (size 2) with a straight-through hard sample:
/// forward is one-hot, backward is the gradient of the soft sample.
torch::Tensor gumbelSoftmaxStraightThrough(const torch::Tensor& logits, double temperature);

using LstmState = std::tuple<torch::Tensor, torch::Tensor>;

struct Prediction {
  torch::Tensor pose;     ///< [B, L, 6] normalized [t; r]
  torch::Tensor logvar;   ///< [B, L, 6] log-variance of the normalized pose
  torch::Tensor mask;     ///< [B, L, D]
  LstmState state;        ///< regressor state after the last step
};

class SelectiveFusionNetImpl : public torch::nn::Module {
 public:
  explicit SelectiveFusionNetImpl(const NetworkConfig& config);

  /// Encoders + fusion for N pairs: images [N, 2C, H, W] 0..255, imu [N, S, 7] raw.
  std::tuple<torch::Tensor, torch::Tensor> encodePairs(const torch::Tensor& images, const torch::Tensor& imu,
                                                       double temperature, MaskMode mode);
  /// Regressor over fused features [B, L, D]; `state` continues a stream (unidirectional).
  std::tuple<torch::Tensor, torch::Tensor, LstmState> regress(const torch::Tensor& fused,
                                                              const std::optional<LstmState>& state = std::nullopt);
  /// The whole network on [B, L, ...] batches.
  Prediction forward(const torch::Tensor& images, const torch::Tensor& imu, double temperature, MaskMode mode);

  /// Normalization statistics (buffers, saved with the weights).
  void setNormalization(const torch::Tensor& imu_mean, const torch::Tensor& imu_std, const torch::Tensor& target_mean,
                        const torch::Tensor& target_std);
  torch::Tensor normalizeTargets(const torch::Tensor& targets) const;  ///< [..., 6] physical -> normalized
  torch::Tensor denormalizePose(const torch::Tensor& pose) const;      ///< [..., 6] normalized -> physical
  torch::Tensor targetStd() const { return target_std_; }

  const NetworkConfig& config() const { return config_; }
  int fusedSize() const { return fusion_->outputSize(); }
  int visualSize() const { return config_.visual.feature_size; }

 private:
  NetworkConfig config_;
  FlowNetSEncoder visual_{nullptr};
  InertialEncoder inertial_{nullptr};
  Fusion fusion_{nullptr};
  torch::nn::LSTM regressor_{nullptr};
  torch::nn::Linear translation_head_{nullptr};
  torch::nn::Linear rotation_head_{nullptr};
  torch::nn::Linear logvar_head_{nullptr};
  torch::Tensor imu_mean_, imu_std_, target_mean_, target_std_;
};
TORCH_MODULE(SelectiveFusionNet);

/// Temperature of the Gumbel-softmax at `epoch` (linear annealing, then constant).
double gumbelTemperature(const FusionConfig& config, int epoch);

}  // namespace ssf::learned
