#pragma once
// FlowNetS refinement decoder (Dosovitskiy et al. 2015, Fig. 3) on the visual encoder's
// feature pyramid, for pretraining the encoder on exact simulator flow (issue 8 item 3).
// Private to learned/ (torch).
//
// From the coarsest level down: flow6 = predict(conv6); then for l = 5, 4, 3, 2
//   concat_l = [conv_l, leaky(deconv_l(concat_{l+1})), upsample(flow_{l+1})]
//   flow_l   = predict(concat_l)
// (concat_6 = conv6). deconv_l is a 4x4 stride-2 transposed conv with FlowNetS' widths
// 512, 256, 128, 64 (scaled like the encoder); upsample is a learned 4x4 stride-2
// transposed conv 2 -> 2; predict is a 3x3 conv -> 2. flow_l has stride 2^l.
//
// Units: like FlowNetS, predictions are flow / kFlowDivisor in pixels of the network
// input at every scale (a coarse level does not shrink the flow values).
#include <vector>

#include <torch/torch.h>

namespace ssf::learned {

/// FlowNetS divides target flow by 20 so the outputs are of order one.
inline constexpr double kFlowDivisor = 20.0;

class FlowNetSDecoderImpl : public torch::nn::Module {
 public:
  /// `encoder_channels`: FlowNetSEncoder::channels() (nine convs); `channel_multiplier`
  /// scales the deconv widths as it scales the encoder's.
  FlowNetSDecoderImpl(const std::vector<int>& encoder_channels, double channel_multiplier);

  /// `pyramid`: FlowNetSEncoder::pyramid() (conv1, conv2, conv3_1, conv4_1, conv5_1, conv6).
  /// Returns [flow2, flow3, flow4, flow5, flow6], each [N, 2, H / 2^l, W / 2^l], finest first.
  std::vector<torch::Tensor> forward(const std::vector<torch::Tensor>& pyramid);

 private:
  std::vector<torch::nn::ConvTranspose2d> deconvs_;     ///< deconv5 .. deconv2
  std::vector<torch::nn::ConvTranspose2d> upsamplers_;  ///< flow6->5 .. flow3->2
  std::vector<torch::nn::Conv2d> predictors_;           ///< predict_flow6 .. predict_flow2
};
TORCH_MODULE(FlowNetSDecoder);

}  // namespace ssf::learned
