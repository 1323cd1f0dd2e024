#pragma once
// Conventions shared by the model file (checkpoint.cpp) and the pretrained-encoder
// file (encoder_checkpoint.cpp): archive key names, the content checksum, and how
// shapes are printed in errors.
#include <cstdint>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include <torch/torch.h>

namespace ssf::learned {

/// Archive keys may not contain dots (they name nested archives): "a.b" -> "p_a-b".
std::string archiveKey(const std::string& name);

/// FNV-1a over the texts, in order, then every tensor's name and bytes, in order.
std::int64_t archiveChecksum(std::initializer_list<const std::string*> texts,
                             const std::vector<std::pair<std::string, torch::Tensor>>& tensors);

/// The tensor stored as `name` (under archiveKey(name)). Throws InputError(file, 0, name)
/// when it cannot be read, and with `missing_reason` when the archive lacks it.
torch::Tensor readArchivedTensor(torch::serialize::InputArchive& archive, const std::string& name,
                                 const std::string& file, const std::string& missing_reason);

/// "[16, 2, 7, 7]"
std::string shapeText(const torch::IntArrayRef& sizes);

}  // namespace ssf::learned
