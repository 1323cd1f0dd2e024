// The comparison's plan and its execution (see run_plan.h).
#include "ssf/experiment/run_plan.h"

#include <algorithm>
#include <map>
#include <mutex>

#include "parallel.h"
#include "ssf/core/input_error.h"

namespace ssf::experiment {

RunPlan planComparison(const Experiment& experiment, const std::vector<PreparedDataset>& datasets,
                       const std::filesystem::path& runs_dir, const std::string& build_identity, bool fresh,
                       const std::optional<Shard>& shard) {
  RunPlan plan;
  plan.runs = planRuns(experiment, datasets, runs_dir, build_identity);
  plan.records.resize(plan.runs.size());
  std::map<std::string, std::size_t> first_of_key;
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    const auto [it, inserted] = first_of_key.emplace(plan.runs[i].key, i);
    if (!inserted) {
      plan.shared.emplace_back(i, it->second);
      continue;
    }
    std::optional<RunRecord> cached = fresh ? std::nullopt : loadCachedRun(plan.runs[i]);
    if (cached) {
      plan.records[i] = std::move(*cached);
    } else if (!shard || inShard(first_of_key.size() - 1, *shard)) {
      plan.pending.push_back(i);
    } else {
      plan.missing.push_back(i);
    }
  }
  return plan;
}

void executePending(RunPlan& plan, const Experiment& experiment, const std::vector<PreparedDataset>& datasets,
                    std::size_t jobs, const RunObserver& observer) {
  std::size_t total_frames = 0;
  for (std::size_t i : plan.pending) total_frames += plan.runs[i].frames;
  std::mutex mutex;
  std::size_t frames_done = 0, runs_done = 0;
  auto report_frames = [&] {
    if (observer.frames) observer.frames(frames_done, total_frames);
  };
  parallelFor(plan.pending.size(), jobs, [&](std::size_t k) {
    const RunSpec& run = plan.runs[plan.pending[k]];
    std::size_t reported = 0;
    RunRecord record = executeRun(run, experiment, datasets[run.dataset], [&](std::size_t done, std::size_t) {
      std::lock_guard<std::mutex> lock(mutex);
      frames_done += done - reported;
      reported = done;
      report_frames();
    });
    std::lock_guard<std::mutex> lock(mutex);
    frames_done += run.frames - std::min(reported, run.frames);  // a run that stopped early counts whole
    ++runs_done;
    if (observer.finished) observer.finished(runs_done, plan.pending.size(), run, record);
    report_frames();
    plan.records[plan.pending[k]] = std::move(record);
  });
  for (const auto& [run, original] : plan.shared) plan.records[run] = plan.records[original];
}

void requireCompleteCache(const Experiment& experiment, const RunPlan& plan) {
  if (plan.pending.empty()) return;
  throw InputError("command line", 0, "--report-only",
                   std::to_string(plan.pending.size()) + " of " + std::to_string(plan.runs.size() - plan.shared.size()) +
                       " runs are not in the cache (first: " + runLabel(experiment, plan.runs[plan.pending.front()]) +
                       "); run the missing shards, or compare without --report-only");
}

}  // namespace ssf::experiment
