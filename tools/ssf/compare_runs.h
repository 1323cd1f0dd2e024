#pragma once
// The grid of an experiment (dataset x condition x estimator x seed) as runs with
// content keys, and the execution of one run with its cached result:
//   <runs_dir>/<key>/result.json     status ("ok" | "fail"), reason, diagnostics, timing
//   <runs_dir>/<key>/trajectory.tum  body poses (camera clock)
//   <runs_dir>/<key>/labels.csv      degradation labels (degraded runs)
//   <runs_dir>/<key>/measurements.csv  learned per-frame measurements, when the estimator has them
// result.json is written last (atomically), so a run interrupted midway is redone;
// a result.json whose key matches is reused without running anything.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "compare_datasets.h"
#include "compare_experiment.h"

namespace ssf::cli {

struct RunSpec {
  std::size_t dataset = 0;    ///< index into Experiment::datasets
  std::size_t condition = 0;  ///< index into Experiment::conditions
  std::size_t estimator = 0;  ///< index into Experiment::estimators
  std::uint64_t seed = 0;     ///< degradation seed (clean runs use the first seed only)
  std::optional<DegradationConfig> degradation;  ///< with `seed` applied
  std::string key;            ///< hash of every input that can change the result
  std::filesystem::path dir;  ///< <runs_dir>/<key>
  std::size_t frames = 0;     ///< camera frames (progress weight)
};

struct RunRecord {
  bool ok = false;
  std::string reason;         ///< why it failed (exception, never initialized, diverged)
  nlohmann::json diagnostics; ///< the `ssf run` diagnostics JSON (null when it threw)
  double wall_time_s = 0.0;   ///< [s] of the run that produced it
  bool cached = false;        ///< read from an earlier comparison
  bool has_measurements = false;
};

/// Identity of the ssf build (size and time of the executable), part of every run
/// key so a rebuilt estimator is not answered from an old cache.
std::string buildIdentity();

/// Every run of the grid in a fixed order (dataset, condition, estimator, seed).
/// Skipped datasets (null sequence) get no runs. Conditions limited to datasets or
/// profiles run only there.
std::vector<RunSpec> planRuns(const Experiment& experiment, const std::vector<PreparedDataset>& datasets,
                              const std::filesystem::path& runs_dir, const std::string& build_identity);

/// The cached record when result.json exists with the same key.
std::optional<RunRecord> loadCachedRun(const RunSpec& run);

/// Runs one estimator (never throws for estimator problems: they become a failed
/// record) and writes its files. `progress` gets frames (done, total).
RunRecord executeRun(const RunSpec& run, const Experiment& experiment, const PreparedDataset& dataset,
                     const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace ssf::cli
