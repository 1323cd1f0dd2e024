#pragma once
// A pretrained visual-encoder file (flow pretraining, issue 8 item 3), in the
// conventions of checkpoint.h: format name + version, the config YAML it was trained
// with, the conv1..conv6 weights, a summary line and an FNV-1a checksum over all of
// them. The encoder's FC is not stored: the flow decoder never uses it, so it is
// untrained. Private to learned/ (torch).
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <torch/torch.h>

#include "network.h"
#include "ssf/learned/network_config.h"

namespace ssf::learned {

inline constexpr std::int64_t kEncoderFormatVersion = 1;
inline constexpr const char* kEncoderFormatName = "ssf-flownets-encoder";

/// Writes atomically. `summary`: one human-readable line (data, epochs, validation EPE).
void saveEncoder(const std::filesystem::path& path, const LearnedConfig& config, FlowNetSEncoder& encoder,
                 const std::string& summary);

struct PretrainedEncoder {
  LearnedConfig config;       ///< the config of the pretraining run
  std::string summary;
  std::int64_t format_version = 0;
  std::vector<std::pair<std::string, torch::Tensor>> tensors;  ///< encoder names ("conv1.weight", ...)
};

/// Reads and validates format, version and checksum; throws InputError naming the file.
PretrainedEncoder loadEncoderFile(const std::filesystem::path& path);

/// Copies the stored convs into `encoder`, built from `visual` (same names, same shapes);
/// throws InputError naming the file, the tensor and both shapes on a mismatch.
void initializeEncoder(FlowNetSEncoder& encoder, const VisualEncoderConfig& visual, const PretrainedEncoder& pretrained,
                       const std::string& file);
/// The same for the visual branch of a selective-fusion network.
void initializeVisualEncoder(SelectiveFusionNet& net, const PretrainedEncoder& pretrained, const std::string& file);

}  // namespace ssf::learned
