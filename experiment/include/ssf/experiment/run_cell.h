#pragma once
// Running one cell of the grid, and its cached result:
//   <runs_dir>/<key>/result.json     status ("ok" | "fail"), reason, start, diagnostics, timing
//   <runs_dir>/<key>/trajectory.tum  body poses (camera clock)
//   <runs_dir>/<key>/labels.csv      degradation labels (degraded runs)
//   <runs_dir>/<key>/measurements.csv  learned per-frame measurements, when the estimator has them
// result.json is written last (atomically), so a run interrupted midway is redone;
// a result.json whose key matches is reused without running anything.
#include <cstddef>
#include <functional>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "ssf/experiment/datasets.h"
#include "ssf/experiment/experiment.h"
#include "ssf/experiment/grid.h"

namespace ssf::experiment {

struct RunRecord {
  bool ok = false;
  std::string reason;         ///< why it failed (exception, "never started: ...", diverged)
  std::string started;        ///< how it started: static | dynamic | ground-truth; empty = never
  std::optional<double> started_after_s;  ///< [s] from the first camera frame to its first state
  nlohmann::json diagnostics; ///< the `ssf run` diagnostics JSON (null when it threw)
  double wall_time_s = 0.0;   ///< [s] of the run that produced it
  bool cached = false;        ///< read from an earlier comparison
  bool has_measurements = false;
};

/// The cached record when result.json exists with the same key (and, for an ok run,
/// its trajectory.tum); nullopt for anything else, a damaged file included.
std::optional<RunRecord> loadCachedRun(const RunSpec& run);

/// Runs one estimator (never throws for estimator problems: they become a failed
/// record; an unavailable estimator fails without running) and writes its files.
/// `progress` gets frames (done, total).
RunRecord executeRun(const RunSpec& run, const Experiment& experiment, const PreparedDataset& dataset,
                     const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace ssf::experiment
