// Where the shipped weights are found (see builtin_estimators.h).
#include "builtin_estimators.h"

#include <cstdlib>
#include <system_error>

#ifndef SSF_SOURCE_MODEL_DIR
#define SSF_SOURCE_MODEL_DIR ""
#endif
#ifndef SSF_INSTALLED_MODEL_DIR
#define SSF_INSTALLED_MODEL_DIR ""
#endif

namespace ssf::pipeline_detail {

std::filesystem::path shippedModelPath(const std::string& variant) {
  const std::string file = variant + ".pt";
  if (const char* env = std::getenv("SSF_MODEL_DIR")) return std::filesystem::path(env) / file;
  std::error_code ec;
  for (const char* dir : {SSF_SOURCE_MODEL_DIR, SSF_INSTALLED_MODEL_DIR}) {
    const std::filesystem::path candidate = std::filesystem::path(dir) / file;
    if (*dir != '\0' && std::filesystem::exists(candidate, ec)) return candidate;
  }
  // A relocated install: the models beside the running binary's prefix.
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) return exe.parent_path().parent_path() / "share" / "ssf" / "models" / file;
  return std::filesystem::path(SSF_SOURCE_MODEL_DIR) / file;
}

}  // namespace ssf::pipeline_detail
