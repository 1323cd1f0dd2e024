// What a shard ran (see shard_record.h).
#include "ssf/experiment/shard_record.h"

namespace ssf::experiment {

std::filesystem::path shardRecordPath(const std::filesystem::path& out, const Shard& shard) {
  return out / "shards" / ("shard-" + std::to_string(shard.index) + "-of-" + std::to_string(shard.count) + ".json");
}

nlohmann::json shardRecordJson(const Experiment& experiment, const RunPlan& plan, const Shard& shard,
                               std::size_t jobs, double wall_time_s) {
  nlohmann::json ran = nlohmann::json::array();
  for (std::size_t i : plan.pending) ran.push_back({{"run", runLabel(experiment, plan.runs[i])}, {"key", plan.runs[i].key}});
  return {{"shard", shard.index}, {"of", shard.count}, {"jobs", jobs}, {"wall_time_s", wall_time_s}, {"ran", ran}};
}

}  // namespace ssf::experiment
