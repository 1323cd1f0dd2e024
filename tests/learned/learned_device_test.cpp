// The device-selection logic of `--device cpu|cuda` (training, flow pretraining and
// inference), tested on any machine: CPU is always there, an unknown name or a CUDA this
// libtorch cannot use is refused naming --device, and where CUDA is usable it is chosen.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include "checkpoint.h"
#include "learned_test_support.h"
#include "network.h"
#include "ssf/core/input_error.h"
#include "ssf/learned/learned_frontend.h"
#include "torch_device.h"

namespace ssf::learned {
namespace {

InputError deviceError(const std::string& name) {
  try {
    torchDevice(name);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "'" << name << "' was accepted";
  return InputError("", 0, "", "");
}

TEST(TorchDevice, CpuAlwaysAndCudaOnlyWhereUsable) {
  EXPECT_TRUE(torchDevice("cpu").is_cpu());
  for (const char* bad : {"gpu", "CUDA", "", "cuda:0"}) {
    const InputError e = deviceError(bad);
    EXPECT_EQ(e.field(), "--device") << bad;
    EXPECT_NE(e.problem().find("cpu or cuda"), std::string::npos) << e.problem();
  }
  if (torch::cuda::is_available()) {
    EXPECT_TRUE(torchDevice("cuda").is_cuda());
  } else {
    const InputError e = deviceError("cuda");
    EXPECT_EQ(e.field(), "--device");
    EXPECT_NE(e.problem().find("no usable CUDA device"), std::string::npos) << e.problem();
  }
}

TEST(TorchDevice, InferenceRefusesAnUnusableDeviceBeforeRunning) {
  const auto dir = ssf::test::makeTempDir("learned_device");
  LearnedConfig config;
  config.network = test::tinyNetwork(FusionVariant::kSoft);
  SelectiveFusionNet net(config.network);
  saveModel(dir / "m.pt", config, net);
  LearnedFrontendOptions options;
  EXPECT_NO_THROW(loadLearnedFrontend(dir / "m.pt", options));  // cpu, the default
  options.device = "tpu";
  EXPECT_THROW(loadLearnedFrontend(dir / "m.pt", options), InputError);
  options.device = "cuda";
  if (torch::cuda::is_available()) {
    EXPECT_NO_THROW(loadLearnedFrontend(dir / "m.pt", options));
  } else {
    EXPECT_THROW(loadLearnedFrontend(dir / "m.pt", options), InputError);
  }
}

}  // namespace
}  // namespace ssf::learned
