#include "network.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace ssf::learned {
namespace {

struct ConvSpec {
  const char* name;
  int kernel;
  int stride;
  int channels;  ///< paper width
};

// FlowNetS (Dosovitskiy et al. 2015) encoder, as in the paper's supplement Table 1.
constexpr ConvSpec kFlowNetS[] = {
    {"conv1", 7, 2, 64},    {"conv2", 5, 2, 128},   {"conv3", 5, 2, 256},
    {"conv3_1", 3, 1, 256}, {"conv4", 3, 2, 512},   {"conv4_1", 3, 1, 512},
    {"conv5", 3, 2, 512},   {"conv5_1", 3, 1, 512}, {"conv6", 3, 2, 1024},
};
// Indices into kFlowNetS whose outputs form the pyramid (conv1, conv2, conv3_1, conv4_1, conv5_1, conv6).
constexpr int kPyramidLevels[] = {0, 1, 3, 5, 7, 8};

torch::Tensor leaky(const torch::Tensor& x) { return torch::leaky_relu(x, 0.1); }

torch::nn::LSTMOptions lstmOptions(int input, int hidden, int layers, bool bidirectional, double dropout) {
  return torch::nn::LSTMOptions(input, hidden)
      .num_layers(layers)
      .bidirectional(bidirectional)
      .batch_first(true)
      .dropout(layers > 1 ? dropout : 0.0);  // torch warns about dropout on a single layer
}

}  // namespace

FlowNetSEncoderImpl::FlowNetSEncoderImpl(const VisualEncoderConfig& config) {
  int in_channels = 2 * (config.color ? 3 : 1);
  for (const ConvSpec& spec : kFlowNetS) {
    const int out = std::max(1, static_cast<int>(std::lround(spec.channels * config.channel_multiplier)));
    convs_.push_back(register_module(
        spec.name, torch::nn::Conv2d(torch::nn::Conv2dOptions(in_channels, out, spec.kernel)
                                         .stride(spec.stride)
                                         .padding(spec.kernel / 2))));
    channels_.push_back(out);
    in_channels = out;
  }
  // He initialization for LeakyReLU(0.1), as FlowNet does: torch's default conv init
  // shrinks the activation variance by ~6x per layer, so after nine layers the visual
  // feature is a constant and the vision branch never starts learning.
  torch::NoGradGuard no_grad;
  for (auto& conv : convs_) {
    torch::nn::init::kaiming_normal_(conv->weight, 0.1, torch::kFanIn, torch::kLeakyReLU);
    torch::nn::init::zeros_(conv->bias);
  }
  const int flat = in_channels * (config.image_height / 64) * (config.image_width / 64);
  fc_ = register_module("fc", torch::nn::Linear(flat, config.feature_size));
}

std::vector<torch::Tensor> FlowNetSEncoderImpl::pyramid(const torch::Tensor& pair) {
  std::vector<torch::Tensor> levels;
  torch::Tensor x = pair;
  std::size_t next = 0;
  for (std::size_t i = 0; i < convs_.size(); ++i) {
    x = leaky(convs_[i]->forward(x));
    if (next < std::size(kPyramidLevels) && static_cast<std::size_t>(kPyramidLevels[next]) == i) {
      levels.push_back(x);
      ++next;
    }
  }
  return levels;
}

torch::Tensor FlowNetSEncoderImpl::forward(const torch::Tensor& pair) {
  const torch::Tensor top = pyramid(pair).back();
  return leaky(fc_->forward(top.flatten(1)));
}

InertialEncoderImpl::InertialEncoderImpl(const InertialEncoderConfig& config) : hidden_(config.hidden_size) {
  fc_ = register_module("fc", torch::nn::Linear(7, config.fc_size));
  lstm_ = register_module("lstm", torch::nn::LSTM(lstmOptions(config.fc_size, config.hidden_size, config.layers,
                                                              true, config.dropout)));
}

torch::Tensor InertialEncoderImpl::forward(const torch::Tensor& imu) {
  const torch::Tensor x = leaky(fc_->forward(imu));
  const auto [output, state] = lstm_->forward(x);
  const torch::Tensor& h_n = std::get<0>(state);  // [layers * 2, N, hidden]
  const int64_t last = h_n.size(0);
  return torch::cat({h_n[last - 2], h_n[last - 1]}, 1);
}

torch::Tensor gumbelSoftmaxStraightThrough(const torch::Tensor& logits, double temperature) {
  // Uniform in (0, 1) strictly, so both logs stay finite.
  const torch::Tensor u = torch::rand_like(logits).clamp(1e-10, 1.0 - 1e-7);
  const torch::Tensor gumbel = -torch::log(-torch::log(u));
  const torch::Tensor soft = torch::softmax((logits + gumbel) / temperature, -1);
  const torch::Tensor hard = torch::one_hot(soft.argmax(-1), soft.size(-1)).to(soft.dtype());
  return hard - soft.detach() + soft;
}

FusionImpl::FusionImpl(const FusionConfig& config, int visual_size, int inertial_size) : variant_(config.variant) {
  output_size_ = visual_size + (variant_ == FusionVariant::kVisionOnly ? 0 : inertial_size);
  if (variant_ == FusionVariant::kSoft) {
    fc_ = register_module("fc", torch::nn::Linear(output_size_, output_size_));
  } else if (variant_ == FusionVariant::kHard) {
    // Two logits per feature: (keep, drop).
    fc_ = register_module("fc", torch::nn::Linear(output_size_, 2 * output_size_));
  }
}

std::tuple<torch::Tensor, torch::Tensor> FusionImpl::forward(const torch::Tensor& a_visual,
                                                             const torch::Tensor& a_inertial, double temperature,
                                                             MaskMode mode) {
  const torch::Tensor z = variant_ == FusionVariant::kVisionOnly ? a_visual : torch::cat({a_visual, a_inertial}, 1);
  switch (variant_) {
    case FusionVariant::kVisionOnly:
    case FusionVariant::kDirect:
      return {z, torch::ones_like(z)};
    case FusionVariant::kSoft: {
      const torch::Tensor mask = torch::sigmoid(fc_->forward(z));
      return {z * mask, mask};
    }
    case FusionVariant::kHard: {
      const torch::Tensor logits = fc_->forward(z).view({z.size(0), z.size(1), 2});
      torch::Tensor mask;
      if (mode == MaskMode::kStochastic) {
        mask = gumbelSoftmaxStraightThrough(logits, temperature).select(-1, 0);
      } else {
        // Test time: the most likely choice, no noise, so runs are repeatable.
        mask = (logits.select(-1, 0) > logits.select(-1, 1)).to(z.dtype());
      }
      return {z * mask, mask};
    }
  }
  return {z, torch::ones_like(z)};
}

SelectiveFusionNetImpl::SelectiveFusionNetImpl(const NetworkConfig& config) : config_(config) {
  visual_ = register_module("visual", FlowNetSEncoder(config.visual));
  int inertial_size = 0;
  if (config.hasInertial()) {
    inertial_ = register_module("inertial", InertialEncoder(config.inertial));
    inertial_size = inertial_->featureSize();
  }
  fusion_ = register_module("fusion", Fusion(config.fusion, config.visual.feature_size, inertial_size));
  const RegressorConfig& r = config.regressor;
  regressor_ = register_module("regressor", torch::nn::LSTM(lstmOptions(fusion_->outputSize(), r.hidden_size, r.layers,
                                                                        r.bidirectional, r.dropout)));
  const int out = r.hidden_size * (r.bidirectional ? 2 : 1);
  translation_head_ = register_module("translation_head", torch::nn::Linear(out, 3));
  rotation_head_ = register_module("rotation_head", torch::nn::Linear(out, 3));
  logvar_head_ = register_module("logvar_head", torch::nn::Linear(out, 6));
  imu_mean_ = register_buffer("imu_mean", torch::zeros({7}));
  imu_std_ = register_buffer("imu_std", torch::ones({7}));
  target_mean_ = register_buffer("target_mean", torch::zeros({6}));
  target_std_ = register_buffer("target_std", torch::ones({6}));
}

void SelectiveFusionNetImpl::setNormalization(const torch::Tensor& imu_mean, const torch::Tensor& imu_std,
                                              const torch::Tensor& target_mean, const torch::Tensor& target_std) {
  torch::NoGradGuard no_grad;
  imu_mean_.copy_(imu_mean);
  imu_std_.copy_(imu_std);
  target_mean_.copy_(target_mean);
  target_std_.copy_(target_std);
}

torch::Tensor SelectiveFusionNetImpl::normalizeTargets(const torch::Tensor& targets) const {
  return (targets - target_mean_) / target_std_;
}

torch::Tensor SelectiveFusionNetImpl::denormalizePose(const torch::Tensor& pose) const {
  return pose * target_std_ + target_mean_;
}

std::tuple<torch::Tensor, torch::Tensor> SelectiveFusionNetImpl::encodePairs(const torch::Tensor& images,
                                                                             const torch::Tensor& imu,
                                                                             double temperature, MaskMode mode) {
  const torch::Tensor a_visual = visual_->forward(images / 255.0 - 0.5);
  torch::Tensor a_inertial;
  if (inertial_) a_inertial = inertial_->forward((imu - imu_mean_) / imu_std_);
  return fusion_->forward(a_visual, a_inertial, temperature, mode);
}

std::tuple<torch::Tensor, torch::Tensor, LstmState> SelectiveFusionNetImpl::regress(
    const torch::Tensor& fused, const std::optional<LstmState>& state) {
  auto [hidden, new_state] = state ? regressor_->forward(fused, *state) : regressor_->forward(fused);
  const torch::Tensor pose = torch::cat({translation_head_->forward(hidden), rotation_head_->forward(hidden)}, -1);
  return {pose, logvar_head_->forward(hidden), new_state};
}

Prediction SelectiveFusionNetImpl::forward(const torch::Tensor& images, const torch::Tensor& imu, double temperature,
                                           MaskMode mode) {
  const int64_t b = images.size(0), l = images.size(1);
  auto [fused, mask] = encodePairs(images.flatten(0, 1), imu.flatten(0, 1), temperature, mode);
  auto [pose, logvar, state] = regress(fused.view({b, l, -1}));
  return {pose, logvar, mask.view({b, l, -1}), state};
}

double gumbelTemperature(const FusionConfig& config, int epoch) {
  if (config.anneal_epochs <= 0 || epoch >= config.anneal_epochs) return config.temperature_end;
  const double alpha = static_cast<double>(epoch) / config.anneal_epochs;
  return config.temperature_start + alpha * (config.temperature_end - config.temperature_start);
}

}  // namespace ssf::learned
