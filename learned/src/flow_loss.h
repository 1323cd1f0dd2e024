#pragma once
// FlowNetS' multi-scale end-point-error loss and the full-resolution EPE used for
// validation. Private to learned/ (torch).
//
// Target flow is in pixels of the network input, [N, 2, H, W], with `known` [N, 1, H, W]
// (1 where the flow is defined, 0 for sky / unknown). A coarse target is the area
// average of the known pixels in each block (flow values stay in input pixels, as
// FlowNetS' downsampled targets do) with weight = the block's known fraction, so a block
// that sees only sky adds nothing.
#include <utility>
#include <vector>

#include <torch/torch.h>

namespace ssf::learned {

/// FlowNetS weights for flow2 .. flow6 (finest first).
inline const std::vector<double> kFlowNetSScaleWeights = {0.32, 0.08, 0.02, 0.01, 0.005};

/// Area-averages known flow over `factor` x `factor` blocks: (flow [N,2,H/f,W/f], weight [N,1,H/f,W/f]).
std::pair<torch::Tensor, torch::Tensor> downsampleFlow(const torch::Tensor& flow, const torch::Tensor& known,
                                                       int factor);

/// Mean EPE over known pixels, weighted by `weight` [N,1,h,w]: sum(w |p - t|) / sum(w).
torch::Tensor weightedEpe(const torch::Tensor& prediction, const torch::Tensor& target, const torch::Tensor& weight);

/// sum_l weights[l] * weightedEpe(predictions[l], target_l / kFlowDivisor): `predictions`
/// as FlowNetSDecoder returns them (flow / kFlowDivisor, finest first); the scale factor of
/// each level is target height / prediction height.
torch::Tensor multiscaleEpeLoss(const std::vector<torch::Tensor>& predictions, const torch::Tensor& target_flow,
                                const torch::Tensor& known,
                                const std::vector<double>& weights = kFlowNetSScaleWeights);

/// Finest prediction (flow / kFlowDivisor) bilinearly upsampled to the target size and
/// multiplied back [px]: the network's dense flow estimate.
torch::Tensor fullResolutionFlow(const torch::Tensor& finest_prediction, int height, int width);

/// Sum of per-pixel EPE [px] over known pixels and their count (for exact means across batches).
std::pair<double, double> epeSum(const torch::Tensor& flow, const torch::Tensor& target_flow, const torch::Tensor& known);

}  // namespace ssf::learned
