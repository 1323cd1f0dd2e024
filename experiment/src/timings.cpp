// Timings of a comparison (see timings.h).
#include "ssf/experiment/timings.h"

namespace ssf::experiment {
namespace {

nlohmann::json runTimingsJson(const Experiment& experiment, const RunPlan& plan) {
  nlohmann::json runs = nlohmann::json::array();
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    const nlohmann::json& d = plan.records[i].diagnostics;
    runs.push_back({{"run", runLabel(experiment, plan.runs[i])},
                    {"key", plan.runs[i].key},
                    {"cached", plan.records[i].cached},
                    {"wall_time_s", plan.records[i].wall_time_s},
                    {"frames", plan.runs[i].frames},
                    {"frames_per_second", d.is_object() ? d.value("frames_per_second", 0.0) : 0.0},
                    {"timings_ms", d.is_object() && d.contains("timings_ms") ? d["timings_ms"] : nlohmann::json()}});
  }
  return runs;
}

}  // namespace

std::vector<report::RunTiming> runTimings(const RunPlan& plan) {
  std::vector<bool> repeats(plan.runs.size(), false);
  for (const auto& [run, original] : plan.shared) repeats[run] = true;
  std::vector<report::RunTiming> timings;
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    if (repeats[i]) continue;
    const RunRecord& record = plan.records[i];
    report::RunTiming t{i, record.wall_time_s, plan.runs[i].frames, {}, record.cached};
    const nlohmann::json& d = record.diagnostics;
    if (d.is_object() && d.contains("timings_ms") && d["timings_ms"].is_object()) {
      for (const auto& [stage, ms] : d["timings_ms"].items()) {
        if (ms.is_number()) t.stage_ms[stage] = ms.get<double>();
      }
    }
    timings.push_back(std::move(t));
  }
  return timings;
}

RunCounts countRuns(const RunPlan& plan, const std::vector<report::ComparisonRun>& scored) {
  RunCounts counts;
  counts.total = plan.runs.size();
  counts.shared = plan.shared.size();
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    counts.cached += plan.records[i].cached ? 1 : 0;
    counts.failed += scored[i].ok ? 0 : 1;
  }
  return counts;
}

nlohmann::json timingsJson(const Experiment& experiment, const RunPlan& plan, const RunCounts& counts,
                           std::size_t jobs, const PhaseTimes& phases) {
  nlohmann::json timings;
  timings["jobs"] = jobs;
  timings["wall_time_s"] = {{"total", phases.total_s}, {"datasets", phases.datasets_s}, {"runs", phases.runs_s},
                            {"report", phases.report_s}};
  timings["runs"] = runTimingsJson(experiment, plan);
  timings["runs_total"] = counts.total;
  timings["runs_cached"] = counts.cached;
  timings["runs_shared"] = counts.shared;
  timings["runs_failed"] = counts.failed;
  return timings;
}

}  // namespace ssf::experiment
