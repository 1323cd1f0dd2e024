#pragma once
// What each estimator of a comparison cost: frames per second and milliseconds per frame
// by stage, from the runs' wall times and diagnostics. Machine- and load-dependent, so it
// belongs in Document::machine_dependent, never in the deterministic report.
#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "ssf/report/comparison.h"
#include "ssf/report/document.h"

namespace ssf::report {

struct RunTiming {
  std::size_t run = 0;              ///< index into ComparisonInput::runs
  double wall_time_s = 0.0;         ///< [s] the whole run (image loading, front end, estimator)
  std::size_t frames = 0;           ///< camera frames of the run
  std::map<std::string, double> stage_ms;  ///< [ms] mean per call of each stage the estimator times
  bool cached = false;              ///< the time is that of the earlier run that made the cached result
};

/// One row per estimator: runs timed, median / min / max frames per second, median ms per
/// frame of each stage. `jobs`: runs that were executed in parallel.
Section speedSection(const ComparisonInput& input, const std::vector<RunTiming>& timings, std::size_t jobs);

}  // namespace ssf::report
