#pragma once
// What a comparison has to do: the grid's cells, their records (cached ones read in),
// which distinct runs are left to run here, which belong to other shards, and which
// cells repeat an earlier cell's run. Then running what is left, in parallel.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ssf/experiment/datasets.h"
#include "ssf/experiment/experiment.h"
#include "ssf/experiment/grid.h"
#include "ssf/experiment/run_cell.h"
#include "ssf/experiment/shard.h"

namespace ssf::experiment {

struct RunPlan {
  std::vector<RunSpec> runs;         ///< every cell (planRuns order)
  std::vector<RunRecord> records;    ///< per cell; filled for cached cells, then by executePending
  std::vector<std::size_t> pending;  ///< runs to execute here
  std::vector<std::size_t> missing;  ///< distinct runs neither cached nor run here (other shards)
  /// Cells with identical inputs (a sweep's rate 0 and the clean condition) share one run:
  /// (cell, the earlier cell it repeats).
  std::vector<std::pair<std::size_t, std::size_t>> shared;
};

/// Expands the grid into `runs_dir` and reads the cache (none with `fresh`). Distinct
/// runs are numbered in plan order; with a shard only its share is pending, the
/// rest missing.
RunPlan planComparison(const Experiment& experiment, const std::vector<PreparedDataset>& datasets,
                       const std::filesystem::path& runs_dir, const std::string& build_identity, bool fresh,
                       const std::optional<Shard>& shard);

/// What executePending reports; called one at a time (never concurrently), each may be empty.
struct RunObserver {
  /// Frames done over every pending run (done, total), after frames and after each run.
  std::function<void(std::size_t done, std::size_t total)> frames;
  /// A finished run: how many are done of how many, the cell and its record.
  std::function<void(std::size_t done, std::size_t count, const RunSpec& run, const RunRecord& record)> finished;
};

/// Runs the pending runs on up to `jobs` threads, then gives the shared cells their
/// original's record.
void executePending(RunPlan& plan, const Experiment& experiment, const std::vector<PreparedDataset>& datasets,
                    std::size_t jobs, const RunObserver& observer = {});

/// Throws InputError (option --report-only) while runs are missing from the cache,
/// naming the first.
void requireCompleteCache(const Experiment& experiment, const RunPlan& plan);

}  // namespace ssf::experiment
