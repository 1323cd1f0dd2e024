#pragma once
// Where tests find the real data of ../shared/data and scratch folders.
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>

#include <gtest/gtest.h>

namespace ssf::test {

/// ../shared/data beside the checkout, or $SSF_SHARED_DATA; empty when absent.
inline std::filesystem::path sharedDataDir() {
  if (const char* env = std::getenv("SSF_SHARED_DATA")) return env;
  const std::filesystem::path dir = SSF_SHARED_DATA_DIR;
  return std::filesystem::exists(dir) ? dir : std::filesystem::path{};
}

/// A fresh empty folder under the build tree, unique per call.
inline std::filesystem::path makeTempDir(const std::string& tag) {
  static std::mt19937_64 rng(std::random_device{}());
  const auto dir = std::filesystem::path(SSF_BINARY_DIR) / "test_tmp" /
                   (tag + "_" + std::to_string(rng()));
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace ssf::test

/// Skips the current test with a clear message when the real data is absent.
#define SSF_REQUIRE_SHARED_DATA(relative)                                                   \
  do {                                                                                      \
    if (ssf::test::sharedDataDir().empty() ||                                               \
        !std::filesystem::exists(ssf::test::sharedDataDir() / (relative))) {                \
      GTEST_SKIP() << "real data not found: " << (relative)                                 \
                   << " (expected under ../shared/data or $SSF_SHARED_DATA)";               \
    }                                                                                       \
  } while (0)
