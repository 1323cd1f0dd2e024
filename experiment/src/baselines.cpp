// Per-frame baselines from the datasets themselves (see baselines.h).
#include "ssf/experiment/baselines.h"

#include <exception>
#include <optional>
#include <set>
#include <tuple>

#include "parallel.h"
#include "ssf/degradations/degraded_sequence.h"
#include "ssf/evaluation/frame_baselines.h"

namespace ssf::experiment {
namespace {

/// The two baselines of one (dataset, condition, seed) cell; throws for a dataset problem.
std::vector<report::ComparisonBaseline> cellBaselines(const Experiment& experiment, const Sequence& sequence,
                                                      const Trajectory& ground_truth, const RunSpec& run) {
  const evaluation::FrameErrorOptions options = frameErrorOptions(experiment, sequence);
  const std::vector<TimestampNs> frames = cameraFrameTimes(sequence);
  const auto truth = evaluation::groundTruthRelativePoses(ground_truth, frames, options);
  std::vector<TimestampNs> frames_imu;
  for (const TimestampNs t : frames) frames_imu.push_back(t + options.time_offset_ns);
  // The IMU exactly as the estimators of this cell receive it (run_pipeline.cpp).
  std::optional<DegradedSequence> degraded;
  if (run.degradation) degraded.emplace(sequence, *run.degradation);
  const std::vector<ImuSample>& imu = degraded ? degraded->degraded().imu : sequence.imu;
  auto make = [&](const char* name, const evaluation::FrameRelativeErrors& errors) {
    report::ComparisonBaseline b;
    b.dataset = run.dataset;
    b.condition = run.condition;
    b.seed = run.seed;
    b.name = name;
    b.errors = errors.summary;
    return b;
  };
  std::vector<report::ComparisonBaseline> found;
  found.push_back(make("constant velocity (oracle)",
                       evaluation::scoreRelativeMotions(truth, evaluation::constantVelocityPredictions(truth))));
  found.push_back(make("gyro integration",
                       evaluation::scoreRelativeMotions(
                           truth, evaluation::gyroIntegrationPredictions(imu, frames_imu), false, true)));
  return found;
}

}  // namespace

std::vector<TimestampNs> cameraFrameTimes(const Sequence& sequence) {
  std::vector<TimestampNs> times;
  for (const auto& frame : sequence.cameras.front().frames) times.push_back(frame.t_ns);
  return times;
}

evaluation::FrameErrorOptions frameErrorOptions(const Experiment& experiment, const Sequence& sequence) {
  evaluation::FrameErrorOptions options;
  options.time_offset_ns = sequence.cameras.front().calibration.time_offset_ns;
  options.ground_truth = experiment.evaluation.association;
  return options;
}

std::vector<report::ComparisonBaseline> computeBaselines(const Experiment& experiment,
                                                         const std::vector<PreparedDataset>& datasets,
                                                         const std::vector<Trajectory>& ground_truth,
                                                         const std::vector<RunSpec>& runs, std::size_t jobs,
                                                         std::vector<std::string>* problems) {
  // One entry per distinct (dataset, condition, seed), in run order.
  std::vector<const RunSpec*> cells;
  std::set<std::tuple<std::size_t, std::size_t, std::uint64_t>> seen;
  for (const RunSpec& run : runs) {
    if (seen.insert({run.dataset, run.condition, run.seed}).second) cells.push_back(&run);
  }
  std::vector<std::vector<report::ComparisonBaseline>> found(cells.size());
  std::vector<std::string> problem_of(cells.size());
  parallelFor(cells.size(), jobs, [&](std::size_t i) {
    const RunSpec& run = *cells[i];
    try {
      found[i] = cellBaselines(experiment, *datasets[run.dataset].sequence, ground_truth[run.dataset], run);
    } catch (const std::exception& e) {
      found[i].clear();  // no baseline rather than a wrong one; the estimators' rows stand alone
      problem_of[i] = "per-frame baselines of " + experiment.datasets[run.dataset].name + "/" +
                      experiment.conditions[run.condition].name + " seed " + std::to_string(run.seed) + ": " + e.what();
    }
  });
  for (const std::string& e : problem_of) {
    if (!e.empty() && problems) problems->push_back(e);
  }
  std::vector<report::ComparisonBaseline> out;
  for (auto& list : found) {
    for (auto& b : list) out.push_back(std::move(b));
  }
  return out;
}

}  // namespace ssf::experiment
