#pragma once
// The datasets of an experiment, made ready to run: simulated and real-motion ones are
// rendered once into the comparison's cache folder (keyed by dataset_key.h, so an
// unchanged spec is never rendered twice), folders are checked; then each is read once
// and shared read-only by every run on it.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ssf/datasets/sequence.h"
#include "ssf/core/stamped_pose.h"
#include "ssf/experiment/experiment.h"

namespace ssf::experiment {

struct PreparedDataset {
  std::filesystem::path folder;               ///< EuRoC ASL / KITTI raw folder to read
  std::shared_ptr<const Sequence> sequence;   ///< nullptr when skipped
  std::string skipped_reason;                 ///< why it was skipped (optional folder absent)
  std::string key;                            ///< content key: changes when the data would
  bool generated = false;                     ///< rendered by this call (not found in the cache)
};

/// Renders (simulated or real motion, when not cached) or checks (folder) and reads the
/// dataset. `progress` gets rendered frames (done, total). Real motions are rendered by
/// `ssf simulate --trajectory` run as a child process of `ssf_executable`; empty = this
/// process's own executable (the `ssf` CLI when it calls). Thread-safe for distinct specs.
/// Throws InputError for a missing non-optional input or unreadable data.
PreparedDataset prepareDataset(const DatasetSpec& spec, const std::filesystem::path& cache_dir,
                               const std::function<void(std::size_t, std::size_t)>& progress = {},
                               const std::filesystem::path& ssf_executable = {});

/// What prepareDatasets reports; called one at a time (never concurrently), each may be empty.
struct DatasetObserver {
  std::function<void(const std::string& name)> removed_stale;  ///< a killed comparison's render, removed
  std::function<void(std::size_t dataset, std::size_t done, std::size_t total)> rendering;  ///< frames rendered
  std::function<void(std::size_t dataset, const PreparedDataset& prepared)> prepared;
};

/// Removes what a killed comparison left in `cache_dir` (removeStaleRenders), then
/// prepares every dataset of `experiment` on up to `jobs` threads, in experiment order.
std::vector<PreparedDataset> prepareDatasets(const Experiment& experiment, const std::filesystem::path& cache_dir,
                                             std::size_t jobs, const DatasetObserver& observer = {});

/// Removes what a killed comparison on this host left in `cache_dir`: render folders
/// "<name>-<key>.partial-<host>-<pid>..." whose process is gone (another host's, or a
/// live process's, are left alone). Returns the names removed.
std::vector<std::string> removeStaleRenders(const std::filesystem::path& cache_dir);

/// Ground truth as a trajectory on the IMU clock (what evaluation compares against).
Trajectory groundTruthTrajectory(const Sequence& sequence);

}  // namespace ssf::experiment
