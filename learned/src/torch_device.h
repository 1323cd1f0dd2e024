#pragma once
// The torch device a command asked for (`--device cpu|cuda`), checked once for the
// trainer, the flow pretrainer and inference (LearnedFrontendOptions::device) alike.
#include <string>

#include <torch/torch.h>

namespace ssf::learned {

/// Throws InputError (command line, --device) for an unknown name or an unusable CUDA.
torch::Device torchDevice(const std::string& name);

}  // namespace ssf::learned
