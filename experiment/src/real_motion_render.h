#pragma once
// Real-motion datasets are rendered by `ssf simulate --trajectory`, run as a child
// process, so the comparison renders them exactly as the command does.
#include <filesystem>

#include "ssf/experiment/experiment.h"

namespace ssf::experiment {

/// Runs `ssf_executable simulate --trajectory ...` for `spec` into `out` (no shell
/// involved); an empty `ssf_executable` is this process's own executable. Throws
/// InputError when the renderer fails, runtime_error when it cannot be started.
void renderRealMotion(const DatasetSpec& spec, const std::filesystem::path& out,
                      const std::filesystem::path& ssf_executable);

}  // namespace ssf::experiment
