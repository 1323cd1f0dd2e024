#include "flow_loss.h"

#include <stdexcept>

#include "flow_decoder.h"

namespace ssf::learned {
namespace {

// Guards the division by a block's known fraction where the block is all sky.
constexpr double kTiny = 1e-8;

}  // namespace

std::pair<torch::Tensor, torch::Tensor> downsampleFlow(const torch::Tensor& flow, const torch::Tensor& known,
                                                       int factor) {
  if (factor == 1) return {flow * known, known};
  namespace F = torch::nn::functional;
  const auto pool = F::AvgPool2dFuncOptions(factor).stride(factor);
  const torch::Tensor weight = F::avg_pool2d(known, pool);
  const torch::Tensor sum = F::avg_pool2d(flow * known, pool);
  return {sum / weight.clamp_min(kTiny), weight};
}

torch::Tensor weightedEpe(const torch::Tensor& prediction, const torch::Tensor& target, const torch::Tensor& weight) {
  // norm's gradient is defined as 0 where the error is exactly 0.
  const torch::Tensor epe = (prediction - target).norm(2, 1, /*keepdim=*/true);
  return (epe * weight).sum() / weight.sum().clamp_min(kTiny);
}

torch::Tensor multiscaleEpeLoss(const std::vector<torch::Tensor>& predictions, const torch::Tensor& target_flow,
                                const torch::Tensor& known, const std::vector<double>& weights) {
  if (predictions.size() != weights.size()) {
    throw std::invalid_argument("multiscaleEpeLoss: " + std::to_string(predictions.size()) + " predictions but " +
                                std::to_string(weights.size()) + " weights");
  }
  // The flow is multiplied by the mask before pooling, so unknown (NaN-free, zeroed) pixels add nothing.
  const torch::Tensor clean = target_flow * known;
  torch::Tensor total = torch::zeros({}, target_flow.options());
  for (std::size_t l = 0; l < predictions.size(); ++l) {
    const int64_t factor = target_flow.size(2) / predictions[l].size(2);
    if (factor * predictions[l].size(2) != target_flow.size(2) ||
        factor * predictions[l].size(3) != target_flow.size(3)) {
      throw std::invalid_argument("multiscaleEpeLoss: prediction size does not divide the target size");
    }
    const auto [target_l, weight_l] = downsampleFlow(clean, known, static_cast<int>(factor));
    total = total + weights[l] * weightedEpe(predictions[l], target_l / kFlowDivisor, weight_l);
  }
  return total;
}

torch::Tensor fullResolutionFlow(const torch::Tensor& finest_prediction, int height, int width) {
  namespace F = torch::nn::functional;
  return kFlowDivisor * F::interpolate(finest_prediction, F::InterpolateFuncOptions()
                                                              .size(std::vector<int64_t>{height, width})
                                                              .mode(torch::kBilinear)
                                                              .align_corners(false));
}

std::pair<double, double> epeSum(const torch::Tensor& flow, const torch::Tensor& target_flow,
                                 const torch::Tensor& known) {
  const torch::Tensor epe = (flow - target_flow * known).norm(2, 1, true) * known;
  return {epe.sum().item<double>(), known.sum().item<double>()};
}

}  // namespace ssf::learned
