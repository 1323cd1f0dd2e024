// FNV-1a 64 over length-prefixed pieces (see stable_hash.h).
#include "ssf/experiment/stable_hash.h"

#include <cstdio>
#include <fstream>

namespace ssf::experiment {

void StableHash::mix(const char* data, std::size_t size) {
  for (std::size_t i = 0; i < size; ++i) {
    state_ ^= static_cast<unsigned char>(data[i]);
    state_ *= 1099511628211ull;
  }
}

StableHash& StableHash::add(const std::string& text) {
  const std::string length = std::to_string(text.size()) + ":";
  mix(length.data(), length.size());
  mix(text.data(), text.size());
  return *this;
}

StableHash& StableHash::addFileContents(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return add("<unreadable " + path.string() + ">");
  char buffer[1 << 16];
  std::size_t total = 0;
  while (in) {
    in.read(buffer, sizeof(buffer));
    const std::size_t n = static_cast<std::size_t>(in.gcount());
    mix(buffer, n);
    total += n;
  }
  return add("<" + std::to_string(total) + " bytes>");
}

std::string StableHash::hex() const {
  char out[17];
  std::snprintf(out, sizeof(out), "%016llx", static_cast<unsigned long long>(state_));
  return out;
}

}  // namespace ssf::experiment
