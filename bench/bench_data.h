#pragma once
// Where the benchmarks find the shared data (../shared/data, or $SSF_SHARED_DATA) and the
// source tree's config folder. Each benchmark target defines SSF_SHARED_DATA_DIR (and
// SSF_SOURCE_DIR where it reads config) in bench/CMakeLists.txt.
#include <cstdlib>
#include <filesystem>

namespace ssf::bench {

inline std::filesystem::path sharedDataDir() {
  if (const char* env = std::getenv("SSF_SHARED_DATA")) return env;
  return SSF_SHARED_DATA_DIR;
}

#ifdef SSF_SOURCE_DIR
inline std::filesystem::path simulatorConfigDir() {
  return std::filesystem::path(SSF_SOURCE_DIR) / "config" / "simulator";
}
#endif

}  // namespace ssf::bench
