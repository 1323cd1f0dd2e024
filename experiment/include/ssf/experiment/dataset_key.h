#pragma once
// The content key of a dataset, part of every run key and of a render's cache folder
// (<cache_dir>/<name>-<key>): it changes when the data would, and not for its name.
#include <string>

#include "ssf/experiment/experiment.h"

namespace ssf::experiment {

/// Simulated: profile, seed, duration, resolution and the simulator config's contents.
/// Real motion: seed, frames, resolution and the trajectory (file contents or folder
/// listing). Folder: its absolute path and listing (paths, sizes, modification times).
std::string datasetKey(const DatasetSpec& spec);

}  // namespace ssf::experiment
