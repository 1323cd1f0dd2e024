#pragma once
// Shared by the libFuzzer harnesses: a per-process scratch folder, writing the
// input bytes to a file there, and the one exception type a reader may throw.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "ssf/core/input_error.h"

namespace ssf::fuzz {

/// $TMPDIR/ssf_fuzz_<pid>, created on first use (one folder per fuzzing process).
inline const std::filesystem::path& scratchDir() {
  static const std::filesystem::path dir = [] {
    const auto path = std::filesystem::temp_directory_path() / ("ssf_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(path);
    return path;
  }();
  return dir;
}

/// Writes `bytes` to `path` (truncating), creating parent folders.
inline void writeBytes(const std::filesystem::path& path, std::string_view bytes) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

inline std::string_view asText(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

/// Runs `read`; InputError is the expected answer to bad bytes and is swallowed.
/// Anything else escapes, and libFuzzer reports it as a crash.
template <typename F>
void expectOnlyInputError(F&& read) {
  try {
    read();
  } catch (const ssf::InputError&) {
  }
}

/// Aborts with a message when a property the readers promise does not hold.
#define SSF_FUZZ_CHECK(condition)                                                   \
  do {                                                                              \
    if (!(condition)) {                                                             \
      std::fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #condition); \
      std::abort();                                                                 \
    }                                                                               \
  } while (0)

}  // namespace ssf::fuzz
