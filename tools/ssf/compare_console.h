#pragma once
// What `ssf compare` prints while the engine (ssf::experiment) works: the start line,
// each dataset as it is ready, render and run progress on stderr, one line per finished
// run. The engine reports through observers; only the CLI prints.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "ssf/experiment/datasets.h"
#include "ssf/experiment/experiment.h"
#include "ssf/experiment/run_plan.h"
#include "ssf/experiment/shard.h"
#include "ssf/experiment/timings.h"
#include "ssf/report/writer.h"

namespace ssf::cli {

/// The experiment's size and the estimators it skips.
void printStart(const experiment::Experiment& x, std::size_t jobs);

/// experiment::prepareDatasets into <out>/datasets, printing each dataset and render progress.
std::vector<experiment::PreparedDataset> prepareDatasetsPrinting(const experiment::Experiment& x,
                                                                 const std::filesystem::path& out, std::size_t jobs);

/// experiment::executePending, printing frame progress and each finished run.
void executePendingPrinting(experiment::RunPlan& plan, const experiment::Experiment& x,
                            const std::vector<experiment::PreparedDataset>& datasets, std::size_t jobs);

/// How many cells, how many cached or shared, how many to run.
void printPlan(const experiment::RunPlan& plan);

/// A shard's share before it runs, and where it recorded what it ran (with the
/// `report_only` command line that writes the report once every shard is done).
void printShardStart(const experiment::Shard& shard, const experiment::RunPlan& plan);
void printShardDone(const experiment::Shard& shard, double seconds, const std::filesystem::path& record,
                    const std::string& report_only);

/// The last lines: runs, cached, Fail, wall time, and the report's files.
void printSummary(const experiment::RunCounts& counts, double seconds, const report::WrittenReport& written);

}  // namespace ssf::cli
