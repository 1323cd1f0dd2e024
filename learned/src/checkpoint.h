#pragma once
// One model file: format name + version, the config YAML, the weights and the
// normalization buffers, and a checksum over all of them (torch's archive does not
// notice a flipped byte inside a tensor). Training checkpoints add the optimizer and
// trainer state through `extra`. Private to learned/ (torch).
#include <cstdint>
#include <filesystem>
#include <functional>

#include <torch/torch.h>

#include "network.h"
#include "ssf/learned/network_config.h"

namespace ssf::learned {

inline constexpr std::int64_t kModelFormatVersion = 1;
inline constexpr const char* kModelFormatName = "ssf-selective-fusion";

using ArchiveWriter = std::function<void(torch::serialize::OutputArchive&)>;
using ArchiveReader = std::function<void(torch::serialize::InputArchive&)>;

/// Writes atomically (temporary name, then rename). Throws InputError when it cannot.
void saveModel(const std::filesystem::path& path, const LearnedConfig& config, SelectiveFusionNet& net,
               const ArchiveWriter& extra = {});

struct LoadedModel {
  LearnedConfig config;
  SelectiveFusionNet net{nullptr};
  std::int64_t format_version = 0;
  std::int64_t parameter_count = 0;
};

/// Reads and validates (format, version, config, every tensor's presence and shape,
/// checksum); throws InputError naming the file and what is wrong. The net is in eval mode.
LoadedModel loadModel(const std::filesystem::path& path, const ArchiveReader& extra = {});

/// Only the header (format, version, config); no weights are built.
LoadedModel readModelHeader(const std::filesystem::path& path);

}  // namespace ssf::learned
