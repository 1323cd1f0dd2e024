#pragma once
// What one `--shard K/N` ran, recorded as <out>/shards/shard-K-of-N.json beside the
// shared cache (the report is written later by --report-only from the complete cache).
#include <cstddef>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "ssf/experiment/experiment.h"
#include "ssf/experiment/run_plan.h"
#include "ssf/experiment/shard.h"

namespace ssf::experiment {

/// <out>/shards/shard-K-of-N.json
std::filesystem::path shardRecordPath(const std::filesystem::path& out, const Shard& shard);

/// {shard, of, jobs, wall_time_s, ran: [{run, key}] for the plan's pending runs}.
nlohmann::json shardRecordJson(const Experiment& experiment, const RunPlan& plan, const Shard& shard,
                               std::size_t jobs, double wall_time_s);

}  // namespace ssf::experiment
