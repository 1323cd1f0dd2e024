#include "torch_device.h"

#include "ssf/core/input_error.h"

namespace ssf::learned {

torch::Device torchDevice(const std::string& name) {
  if (name != "cpu" && name != "cuda") {
    throw InputError("command line", 0, "--device", "must be cpu or cuda, got '" + name + "'");
  }
  if (name == "cuda" && !torch::cuda::is_available()) {
    throw InputError("command line", 0, "--device", "cuda requested but this libtorch has no usable CUDA device");
  }
  return torch::Device(name == "cuda" ? torch::kCUDA : torch::kCPU);
}

}  // namespace ssf::learned
