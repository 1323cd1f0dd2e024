// Dataset content keys (see dataset_key.h).
#include "ssf/experiment/dataset_key.h"

#include <algorithm>
#include <filesystem>
#include <system_error>
#include <vector>

#include "ssf/experiment/stable_hash.h"

namespace ssf::experiment {
namespace {

/// Folder identity without reading every image: sorted relative paths, sizes and
/// modification times of every file.
void addFolderListing(StableHash& hash, const std::filesystem::path& folder) {
  std::vector<std::string> entries;
  std::error_code ec;
  for (auto it = std::filesystem::recursive_directory_iterator(folder, ec);
       !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
    if (!it->is_regular_file(ec)) continue;
    const auto size = it->file_size(ec);
    const auto mtime = it->last_write_time(ec).time_since_epoch().count();
    entries.push_back(std::filesystem::relative(it->path(), folder, ec).string() + " " + std::to_string(size) + " " +
                      std::to_string(mtime));
  }
  std::sort(entries.begin(), entries.end());
  for (const std::string& e : entries) hash.add(e);
}

}  // namespace

std::string datasetKey(const DatasetSpec& spec) {
  StableHash hash;
  if (spec.kind == DatasetSpec::Kind::kSimulated) {
    hash.add("simulated-v1").add(spec.profile).add(std::to_string(spec.seed)).add(std::to_string(spec.duration_s));
    hash.add(std::to_string(spec.width) + "x" + std::to_string(spec.height));
    if (spec.simulator_config.empty()) {
      hash.add("built-in profile");
    } else {
      hash.addFileContents(spec.simulator_config);
    }
  } else if (spec.kind == DatasetSpec::Kind::kRealMotion) {
    hash.add("real-motion-v1").add(std::to_string(spec.seed)).add(std::to_string(spec.max_frames));
    hash.add(spec.resolution_given ? std::to_string(spec.width) + "x" + std::to_string(spec.height) : "default size");
    if (std::filesystem::is_directory(spec.trajectory)) {
      addFolderListing(hash, spec.trajectory);
    } else {
      hash.addFileContents(spec.trajectory);
    }
    if (!spec.times.empty()) hash.addFileContents(spec.times);
  } else {
    hash.add("folder-v1").add(std::filesystem::absolute(spec.path).lexically_normal().string());
    addFolderListing(hash, spec.path);
  }
  return hash.hex();
}

}  // namespace ssf::experiment
