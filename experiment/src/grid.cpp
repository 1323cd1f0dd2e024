// Grid expansion (see grid.h).
#include "ssf/experiment/grid.h"

#include <algorithm>

#include "ssf/experiment/run_key.h"

namespace ssf::experiment {

bool conditionApplies(const ConditionSpec& condition, const DatasetSpec& dataset) {
  auto contains = [](const std::vector<std::string>& list, const std::string& value) {
    return std::find(list.begin(), list.end(), value) != list.end();
  };
  if (!condition.datasets.empty() && !contains(condition.datasets, dataset.name)) return false;
  if (!condition.profiles.empty() && !contains(condition.profiles, dataset.profile)) return false;
  return true;
}

std::vector<RunSpec> planRuns(const Experiment& experiment, const std::vector<PreparedDataset>& datasets,
                              const std::filesystem::path& runs_dir, const std::string& build_identity) {
  std::vector<RunSpec> runs;
  for (std::size_t d = 0; d < experiment.datasets.size(); ++d) {
    if (!datasets[d].sequence) continue;
    const std::size_t frames = datasets[d].sequence->cameras.front().frames.size();
    for (std::size_t c = 0; c < experiment.conditions.size(); ++c) {
      const ConditionSpec& condition = experiment.conditions[c];
      if (!conditionApplies(condition, experiment.datasets[d])) continue;
      for (std::size_t e = 0; e < experiment.estimators.size(); ++e) {
        // A clean run does not depend on the degradation seed: run it once.
        const std::size_t seed_count = condition.degradation ? experiment.seeds.size() : 1;
        for (std::size_t s = 0; s < seed_count; ++s) {
          for (std::size_t start = 0; start < experiment.starts.size(); ++start) {
            RunSpec run;
            run.dataset = d;
            run.condition = c;
            run.estimator = e;
            run.seed = experiment.seeds[s];
            run.start = start;
            run.degradation = condition.degradation;
            if (run.degradation) run.degradation->seed = run.seed;
            run.frames = frames;
            run.key = runKey(experiment, datasets[d], run, build_identity);
            run.dir = runs_dir / run.key;
            runs.push_back(std::move(run));
          }
        }
      }
    }
  }
  return runs;
}

std::string runLabel(const Experiment& x, const RunSpec& run) {
  return x.datasets[run.dataset].name + "/" + x.conditions[run.condition].name + "/" +
         x.estimators[run.estimator].label + (run.degradation ? " seed " + std::to_string(run.seed) : "") +
         (x.starts.size() > 1 ? " (" + x.starts[run.start] + " start)" : "");
}

std::string estimatorStartLabel(const Experiment& x, std::size_t estimator, std::size_t start) {
  const std::string& label = x.estimators[estimator].label;
  return x.starts.size() > 1 ? label + " (" + x.starts[start] + " start)" : label;
}

}  // namespace ssf::experiment
