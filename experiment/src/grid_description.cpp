// The grid as the report names it (describeGrid, describeDataset in comparison_input.h).
#include <cstdio>

#include "ssf/experiment/comparison_input.h"

namespace ssf::experiment {
namespace {

std::string fixed(double value, int decimals) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.*f", decimals, value);
  return text;
}

/// Ground-truth path length over the camera frames' span (real-motion renders keep the
/// whole flight's ground truth, but only the rendered frames are evaluated).
double pathLength(const Sequence& sequence) {
  const auto& frames = sequence.cameras.front().frames;
  if (frames.empty()) return 0.0;
  const TimestampNs td = sequence.cameras.front().calibration.time_offset_ns;
  const TimestampNs first = frames.front().t_ns + td, last = frames.back().t_ns + td;
  double length = 0.0;
  for (std::size_t i = 1; i < sequence.ground_truth.size(); ++i) {
    const GroundTruthState& a = sequence.ground_truth[i - 1];
    const GroundTruthState& b = sequence.ground_truth[i];
    if (a.t_ns >= first && b.t_ns <= last) length += (b.T_W_B.translation() - a.T_W_B.translation()).norm();
  }
  return length;
}

/// One degradation kind alone (the paper's Table 1 columns).
bool isSingleKind(const DegradationConfig& c) {
  int kinds = 0;
  for (double p : {c.occlusion.event.probability, c.blur_noise.event.probability, c.missing_image.event.probability,
                   c.imu_noise_bias.event.probability, c.missing_imu.event.probability,
                   c.spatial_misalignment.event.probability, c.temporal_misalignment.event.probability}) {
    kinds += p > 0.0 ? 1 : 0;
  }
  return kinds == 1;
}

}  // namespace

std::string describeDataset(const DatasetSpec& spec, const PreparedDataset& prepared) {
  std::string text = spec.kind == DatasetSpec::Kind::kSimulated
                         ? "simulated " + spec.profile + ", seed " + std::to_string(spec.seed) + ", " +
                               fixed(spec.duration_s, 1) + " s, " + std::to_string(spec.width) + "x" +
                               std::to_string(spec.height)
                         : spec.kind == DatasetSpec::Kind::kRealMotion
                             ? "rendered along the real motion " + spec.trajectory.filename().string() +
                                   (spec.max_frames ? " (first " + std::to_string(spec.max_frames) + " frames)" : "")
                             : "folder " + spec.path.string();
  if (prepared.sequence) {
    text += ", " + std::to_string(prepared.sequence->cameras.front().frames.size()) + " frames, " +
            fixed(pathLength(*prepared.sequence), 1) + " m path";
  }
  return text;
}

void describeGrid(const Experiment& experiment, const std::vector<PreparedDataset>& datasets,
                  report::ComparisonInput& input) {
  for (std::size_t d = 0; d < experiment.datasets.size(); ++d) {
    input.datasets.push_back({experiment.datasets[d].name, experiment.datasets[d].profile,
                              describeDataset(experiment.datasets[d], datasets[d])});
    if (!datasets[d].sequence) input.skipped_datasets.emplace_back(experiment.datasets[d].name, datasets[d].skipped_reason);
  }
  for (const ConditionSpec& c : experiment.conditions) {
    input.conditions.push_back({c.name, c.description, !c.degradation.has_value(),
                                c.degradation.has_value() && isSingleKind(*c.degradation), c.sweep, c.intensity,
                                c.intensity_label});
  }
  const bool several_starts = experiment.starts.size() > 1;
  if (several_starts) input.starts = experiment.starts;
  for (std::size_t e = 0; e < experiment.estimators.size(); ++e) {
    const EstimatorSpec& spec = experiment.estimators[e];
    for (std::size_t s = 0; s < (several_starts ? experiment.starts.size() : 1); ++s) {
      report::ComparisonEstimator row{estimatorStartLabel(experiment, e, s), report::estimatorFamily(spec.request.name),
                                      spec.request.name};
      if (several_starts) {
        row.start = experiment.starts[s];
        row.base_label = spec.label;
      }
      input.estimators.push_back(std::move(row));
    }
  }
  for (const SkippedEstimator& s : experiment.skipped_estimators) input.skipped_estimators.emplace_back(s.name, s.reason);
}

}  // namespace ssf::experiment
