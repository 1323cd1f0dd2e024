#include "flow_decoder.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ssf::learned {
namespace {

// FlowNetS deconv5..deconv2 widths (paper size).
constexpr int kDeconvChannels[] = {512, 256, 128, 64};
// Indices into FlowNetSEncoder::channels() of conv5_1, conv4_1, conv3_1, conv2 (the
// skip connections deconv5..deconv2 join) and of conv6.
constexpr int kSkipConv[] = {7, 5, 3, 1};
constexpr int kTopConv = 8;

torch::nn::ConvTranspose2d upConv(int in, int out) {
  // 4x4, stride 2, padding 1: doubles the size exactly.
  return torch::nn::ConvTranspose2d(torch::nn::ConvTranspose2dOptions(in, out, 4).stride(2).padding(1));
}

torch::nn::Conv2d predictFlow(int in) { return torch::nn::Conv2d(torch::nn::Conv2dOptions(in, 2, 3).padding(1)); }

}  // namespace

FlowNetSDecoderImpl::FlowNetSDecoderImpl(const std::vector<int>& encoder_channels, double channel_multiplier) {
  if (encoder_channels.size() != 9) {
    throw std::invalid_argument("FlowNetSDecoder needs the nine FlowNetS encoder widths, got " +
                                std::to_string(encoder_channels.size()));
  }
  int concat = encoder_channels[kTopConv];
  predictors_.push_back(register_module("predict_flow6", predictFlow(concat)));
  for (int i = 0; i < 4; ++i) {
    const int level = 5 - i;
    const int width = std::max(1, static_cast<int>(std::lround(kDeconvChannels[i] * channel_multiplier)));
    deconvs_.push_back(register_module("deconv" + std::to_string(level), upConv(concat, width)));
    upsamplers_.push_back(register_module("upsample_flow" + std::to_string(level + 1) + "_to_" + std::to_string(level),
                                          upConv(2, 2)));
    concat = encoder_channels[kSkipConv[i]] + width + 2;
    predictors_.push_back(register_module("predict_flow" + std::to_string(level), predictFlow(concat)));
  }
  // Same He init as the encoder (LeakyReLU 0.1); flow predictors start near zero flow.
  torch::NoGradGuard no_grad;
  for (auto& d : deconvs_) {
    torch::nn::init::kaiming_normal_(d->weight, 0.1, torch::kFanIn, torch::kLeakyReLU);
    torch::nn::init::zeros_(d->bias);
  }
}

std::vector<torch::Tensor> FlowNetSDecoderImpl::forward(const std::vector<torch::Tensor>& pyramid) {
  if (pyramid.size() != 6) {
    throw std::invalid_argument("FlowNetSDecoder needs the six pyramid levels, got " + std::to_string(pyramid.size()));
  }
  // pyramid: [conv1, conv2, conv3_1, conv4_1, conv5_1, conv6]; skips for levels 5..2 are pyramid[4..1].
  torch::Tensor concat = pyramid[5];
  std::vector<torch::Tensor> coarse_to_fine;
  torch::Tensor flow = predictors_[0]->forward(concat);
  coarse_to_fine.push_back(flow);
  for (std::size_t i = 0; i < deconvs_.size(); ++i) {
    const torch::Tensor& skip = pyramid[4 - i];
    const torch::Tensor up_features = torch::leaky_relu(deconvs_[i]->forward(concat), 0.1);
    const torch::Tensor up_flow = upsamplers_[i]->forward(flow);
    concat = torch::cat({skip, up_features, up_flow}, 1);
    flow = predictors_[i + 1]->forward(concat);
    coarse_to_fine.push_back(flow);
  }
  return {coarse_to_fine.rbegin(), coarse_to_fine.rend()};
}

}  // namespace ssf::learned
