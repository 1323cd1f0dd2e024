#pragma once
// The torch device a training command asked for (`--device cpu|cuda`), checked once
// for the trainer and the flow pretrainer alike.
#include <string>

#include <torch/torch.h>

namespace ssf::learned {

/// Throws InputError (command line, --device) for an unknown name or an unusable CUDA.
torch::Device trainingDevice(const std::string& name);

}  // namespace ssf::learned
