#pragma once
// The grid of an experiment: which cells exist (dataset x condition x estimator x seed x
// start, sweep points being conditions), in a fixed order, each with its content key
// (run_key.h) and its folder in the run cache.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ssf/experiment/datasets.h"
#include "ssf/experiment/experiment.h"

namespace ssf::experiment {

struct RunSpec {
  std::size_t dataset = 0;    ///< index into Experiment::datasets
  std::size_t condition = 0;  ///< index into Experiment::conditions
  std::size_t estimator = 0;  ///< index into Experiment::estimators
  std::uint64_t seed = 0;     ///< degradation seed (clean runs use the first seed only)
  std::size_t start = 0;      ///< index into Experiment::starts
  std::optional<DegradationConfig> degradation;  ///< with `seed` applied
  std::string key;            ///< hash of every input that can change the result
  std::filesystem::path dir;  ///< <runs_dir>/<key>
  std::size_t frames = 0;     ///< camera frames (progress weight)
};

/// Whether `condition` runs on `dataset`: its `datasets` and `profiles` lists, when
/// given, must both name it.
bool conditionApplies(const ConditionSpec& condition, const DatasetSpec& dataset);

/// Every cell of the grid in a fixed order (dataset, condition, estimator, seed, start);
/// a clean condition does not depend on the seed and has one cell per estimator and
/// start, with the first seed. Skipped datasets (null sequence) get no cells. `datasets`
/// is parallel to experiment.datasets.
std::vector<RunSpec> planRuns(const Experiment& experiment, const std::vector<PreparedDataset>& datasets,
                              const std::filesystem::path& runs_dir, const std::string& build_identity);

/// "car/all/msckf seed 2" (the seed only for a degraded cell; " (auto start)" after it
/// when the experiment has several starts), for logs and timings.
std::string runLabel(const Experiment& experiment, const RunSpec& run);

/// "msckf (auto start)" when the experiment has several starts, else the estimator's label.
std::string estimatorStartLabel(const Experiment& experiment, std::size_t estimator, std::size_t start);

}  // namespace ssf::experiment
