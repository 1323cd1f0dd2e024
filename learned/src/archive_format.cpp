#include "archive_format.h"

#include <sstream>

#include "ssf/core/input_error.h"

namespace ssf::learned {

std::string archiveKey(const std::string& name) {
  std::string key = "p_";
  for (char c : name) key += c == '.' ? '-' : c;
  return key;
}

torch::Tensor readArchivedTensor(torch::serialize::InputArchive& archive, const std::string& name,
                                 const std::string& file, const std::string& missing_reason) {
  torch::Tensor stored;
  bool found = false;
  try {
    found = archive.try_read(archiveKey(name), stored);
  } catch (const c10::Error& e) {
    throw InputError(file, 0, name, std::string("unreadable tensor: ") + e.what_without_backtrace());
  }
  if (!found) throw InputError(file, 0, name, missing_reason);
  return stored;
}

std::int64_t archiveChecksum(std::initializer_list<const std::string*> texts,
                             const std::vector<std::pair<std::string, torch::Tensor>>& tensors) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](const void* data, std::size_t n) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) {
      h ^= bytes[i];
      h *= 1099511628211ull;
    }
  };
  for (const std::string* text : texts) mix(text->data(), text->size());
  for (const auto& [name, tensor] : tensors) {
    mix(name.data(), name.size());
    const torch::Tensor t = tensor.detach().to(torch::kCPU).contiguous();
    mix(t.data_ptr(), t.numel() * t.element_size());
  }
  return static_cast<std::int64_t>(h);
}

std::string shapeText(const torch::IntArrayRef& sizes) {
  std::ostringstream out;
  out << "[";
  for (std::size_t i = 0; i < sizes.size(); ++i) out << (i ? ", " : "") << sizes[i];
  out << "]";
  return out.str();
}

}  // namespace ssf::learned
