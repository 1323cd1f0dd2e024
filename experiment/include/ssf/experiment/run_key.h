#pragma once
// The cache key of a run: a hash of every input that can change its result, and of
// nothing else, so an unchanged cell is never run twice and two cells with identical
// inputs (a sweep's rate 0 and the clean condition) share one run.
#include <string>

#include "ssf/experiment/datasets.h"
#include "ssf/experiment/experiment.h"
#include "ssf/experiment/grid.h"

namespace ssf::experiment {

/// Identity of the running build (path, size and time of the executable), part of every
/// run key so a rebuilt estimator is not answered from an old cache.
std::string buildIdentity();

/// Hashes `build_identity`, the dataset's content key, the degradation config with its
/// seed (or "clean"), the estimator name, the contents of its model (the shipped default
/// when none is given), estimator-config and front-end-config files, and the run's
/// start (Experiment::starts[run.start]). Not the labels, names, file paths, metrics or
/// Fail rules.
std::string runKey(const Experiment& experiment, const PreparedDataset& dataset, const RunSpec& run,
                   const std::string& build_identity);

}  // namespace ssf::experiment
