#pragma once
// Rendering a dataset into the cache exactly once, safely against interruption and
// against shards of a job array rendering the same dataset at the same time.
#include <filesystem>
#include <functional>

namespace ssf::experiment {

/// Renders `folder` unless it exists: `render` writes into a temporary folder of this
/// host and process, which is then renamed into place, so an interrupted render is never
/// taken for a cached dataset and concurrent renders do not collide (the first rename
/// wins; the others drop their copy). True when this call rendered it.
bool renderOnce(const std::filesystem::path& folder, const std::function<void(const std::filesystem::path&)>& render);

}  // namespace ssf::experiment
