#pragma once
// Stable content hashes for the comparison cache: the same inputs give the same
// key on every machine and run (FNV-1a 64, not std::hash, which may differ per build).
#include <cstdint>
#include <filesystem>
#include <string>

namespace ssf::experiment {

class StableHash {
 public:
  /// Adds `text` with its length, so ("ab","c") and ("a","bc") differ.
  StableHash& add(const std::string& text);
  /// Adds the bytes of a file (or a marker when it cannot be read).
  StableHash& addFileContents(const std::filesystem::path& path);
  /// 16 lowercase hex digits.
  std::string hex() const;

 private:
  std::uint64_t state_ = 14695981039346656037ull;
  void mix(const char* data, std::size_t size);
};

}  // namespace ssf::experiment
