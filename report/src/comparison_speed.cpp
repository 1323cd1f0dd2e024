// The speed table of a comparison (see comparison_speed.h).
#include "ssf/report/comparison_speed.h"

#include <algorithm>
#include <set>

#include "axis_limits.h"

namespace ssf::report {
namespace {

struct EstimatorTimes {
  std::vector<double> frames_per_second;
  std::map<std::string, std::vector<double>> stage_ms;
  std::size_t cached = 0;
};

std::vector<EstimatorTimes> collect(const ComparisonInput& input, const std::vector<RunTiming>& timings) {
  std::vector<EstimatorTimes> out(input.estimators.size());
  for (const RunTiming& t : timings) {
    if (t.run >= input.runs.size() || t.wall_time_s <= 0.0 || t.frames == 0) continue;
    EstimatorTimes& e = out[input.runs[t.run].estimator];
    e.frames_per_second.push_back(static_cast<double>(t.frames) / t.wall_time_s);
    for (const auto& [stage, ms] : t.stage_ms) e.stage_ms[stage].push_back(ms);
    e.cached += t.cached ? 1 : 0;
  }
  return out;
}

std::vector<std::string> stagesOf(const std::vector<EstimatorTimes>& times) {
  std::set<std::string> stages;
  for (const EstimatorTimes& e : times) {
    for (const auto& [stage, values] : e.stage_ms) stages.insert(stage);
  }
  return {stages.begin(), stages.end()};
}

}  // namespace

Section speedSection(const ComparisonInput& input, const std::vector<RunTiming>& timings, std::size_t jobs) {
  const std::vector<EstimatorTimes> times = collect(input, timings);
  const std::vector<std::string> stages = stagesOf(times);
  Table t;
  t.id = "speed";
  t.title = "Speed per estimator (machine-dependent)";
  t.columns = {"estimator", "family", "runs", "median", "min", "max"};
  t.column_groups = {{"", 3}, {"frames per second", 3}};
  for (const std::string& stage : stages) t.columns.push_back(stage);
  if (!stages.empty()) t.column_groups.push_back({"median ms per call", stages.size()});
  for (std::size_t e = 0; e < input.estimators.size(); ++e) {
    const EstimatorTimes& x = times[e];
    if (x.frames_per_second.empty()) continue;
    const auto [low, high] = std::minmax_element(x.frames_per_second.begin(), x.frames_per_second.end());
    std::vector<Cell> row = {input.estimators[e].label, input.estimators[e].family,
                             std::to_string(x.frames_per_second.size()),
                             Cell(comparison::quantile(x.frames_per_second, 0.5), 1), Cell(*low, 1), Cell(*high, 1)};
    for (const std::string& stage : stages) {
      const auto it = x.stage_ms.find(stage);
      row.push_back(it == x.stage_ms.end() ? Cell("–") : Cell(comparison::quantile(it->second, 0.5), 3));
    }
    t.rows.push_back(std::move(row));
  }
  t.note = "frames per second: camera frames over the whole run's wall time (image loading, front end, estimator), "
           "over every run of the estimator (datasets of different image sizes mixed). Stage times are the "
           "estimator's own means per call, medians over its runs.";
  Section s;
  s.heading = "Speed";
  s.paragraphs.push_back("Measured on this machine with " + std::to_string(jobs) +
                         " runs in parallel; runs answered from the cache keep the time of the run that made them. "
                         "Compare these figures only with others measured in the same session on the same machine.");
  s.tables.push_back(std::move(t));
  return s;
}

}  // namespace ssf::report
