#pragma once
// Wall times of a comparison, kept out of the report (which is identical when the
// experiment is rerun): timings.json and the machine-dependent speed table's input.
#include <cstddef>

#include <nlohmann/json.hpp>

#include "ssf/experiment/experiment.h"
#include "ssf/experiment/run_plan.h"
#include "ssf/report/comparison.h"
#include "ssf/report/comparison_speed.h"

namespace ssf::experiment {

/// Each distinct run's wall time and stage times, for the speed table (a cell sharing an
/// earlier run is timed once, as that run).
std::vector<report::RunTiming> runTimings(const RunPlan& plan);

struct RunCounts {
  std::size_t total = 0;   ///< cells
  std::size_t cached = 0;  ///< read from an earlier comparison
  std::size_t shared = 0;  ///< answered by another cell's identical run
  std::size_t failed = 0;  ///< Fail after scoring
};

/// `scored` is parallel to plan.runs (comparisonInput's runs).
RunCounts countRuns(const RunPlan& plan, const std::vector<report::ComparisonRun>& scored);

struct PhaseTimes {
  double total_s = 0.0;     ///< [s] the whole comparison
  double datasets_s = 0.0;  ///< [s] rendering and reading the datasets
  double runs_s = 0.0;      ///< [s] planning and running
  double report_s = 0.0;    ///< [s] scoring and writing the report
};

/// timings.json: jobs, phase times, per cell (label, key, cached, wall time, frames,
/// frames per second, ms per stage) and the counts.
nlohmann::json timingsJson(const Experiment& experiment, const RunPlan& plan, const RunCounts& counts,
                           std::size_t jobs, const PhaseTimes& phases);

}  // namespace ssf::experiment
