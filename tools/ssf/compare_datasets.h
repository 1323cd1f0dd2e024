#pragma once
// The datasets of an experiment, made ready to run: simulated ones are rendered
// once into the comparison's cache folder (keyed by their spec, so an unchanged
// spec is never rendered twice), folders are checked; then each is read once and
// shared read-only by every run on it.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "compare_experiment.h"
#include "ssf/datasets/sequence.h"

namespace ssf::cli {

struct PreparedDataset {
  std::filesystem::path folder;               ///< EuRoC ASL / KITTI raw folder to read
  std::shared_ptr<const Sequence> sequence;   ///< nullptr when skipped
  std::string skipped_reason;                 ///< why it was skipped (optional folder absent)
  std::string key;                            ///< content key: changes when the data would
  bool generated = false;                     ///< rendered by this call (not found in the cache)
};

/// Where a simulated dataset lives in the cache: <cache_dir>/<name>-<key>.
std::string datasetKey(const DatasetSpec& spec);

/// Renders (simulated, when not cached) or checks (folder) and reads the dataset.
/// `progress` gets rendered frames (done, total). Thread-safe for distinct specs.
/// Throws InputError for a missing non-optional folder or unreadable data.
PreparedDataset prepareDataset(const DatasetSpec& spec, const std::filesystem::path& cache_dir,
                               const std::function<void(std::size_t, std::size_t)>& progress = {});

/// Removes what a killed comparison on this host left in `cache_dir`: render folders
/// "<name>-<key>.partial-<host>-<pid>..." whose process is gone (another host's, or a
/// live process's, are left alone). Returns the names removed.
std::vector<std::string> removeStaleRenders(const std::filesystem::path& cache_dir);

/// Ground truth as a trajectory on the IMU clock (what evaluation compares against).
Trajectory groundTruthTrajectory(const Sequence& sequence);

}  // namespace ssf::cli
