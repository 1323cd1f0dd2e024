// Scoring one run (see scoring.h).
#include "ssf/experiment/scoring.h"

#include <algorithm>
#include <exception>
#include <optional>

#include <nlohmann/json.hpp>

#include "ssf/datasets/trajectory.h"
#include "ssf/evaluation/evaluate.h"
#include "ssf/evaluation/mask_analysis.h"
#include "ssf/evaluation/relative_pose_csv.h"
#include "ssf/experiment/baselines.h"
#include "ssf/experiment/fail_rules.h"

namespace ssf::experiment {
namespace {

/// The estimator's own words for its re-initializations (distinct, at most three).
std::string resetReasons(const nlohmann::json& diagnostics) {
  std::vector<std::string> reasons;
  if (diagnostics.is_object() && diagnostics.contains("failure_events") && diagnostics["failure_events"].is_array()) {
    for (const nlohmann::json& event : diagnostics["failure_events"]) {
      const std::string reason = event.value("reason", std::string());
      if (!reason.empty() && std::find(reasons.begin(), reasons.end(), reason) == reasons.end()) reasons.push_back(reason);
    }
  }
  std::string text;
  for (std::size_t i = 0; i < reasons.size() && i < 3; ++i) text += (i ? "; " : "") + reasons[i];
  if (reasons.size() > 3) text += "; ...";
  return text;
}

/// [s] from the first to the last camera frame.
double cameraSpanSeconds(const Sequence& sequence) {
  const auto& frames = sequence.cameras.front().frames;
  return frames.size() < 2 ? 0.0 : nsToSeconds(frames.back().t_ns - frames.front().t_ns);
}

/// Fills the metrics of `out` from the evaluation of the run's trajectory file.
evaluation::EvaluationResult evaluateRun(const RunSpec& run, const Experiment& experiment, const Sequence& sequence,
                                         const Trajectory& ground_truth, report::ComparisonRun& out) {
  const TimestampNs td = sequence.cameras.front().calibration.time_offset_ns;
  const Trajectory estimate = readTrajectory(run.dir / "trajectory.tum", TrajectoryFormat::kTum);
  std::optional<std::vector<FrameLabel>> labels;
  if (run.degradation) {
    // Labels are stamped on the camera clock; the evaluation pairs on the IMU clock.
    labels = readLabelsCsv(run.dir / "labels.csv");
    for (FrameLabel& l : *labels) l.t_ns += td;
  }
  evaluation::EvaluationOptions options = experiment.evaluation;
  options.association.estimate_time_offset_ns = td;
  evaluation::EvaluationResult result = evaluation::evaluate(ground_truth, estimate, options, labels);
  // The paper's per-frame table at the camera frame times, missing frames counted.
  out.frame_errors = evaluation::frameRelativeErrors(ground_truth, estimate, cameraFrameTimes(sequence),
                                                     frameErrorOptions(experiment, sequence)).summary;
  const evaluation::Metric* f2f = result.find("frame_to_frame");
  const evaluation::Metric* ate = result.find("ate");
  out.t_mae_m = f2f->translation_stats.mean;
  out.r_mae_deg = f2f->rotation_stats.mean;
  out.ate_rmse_m = ate->translation_stats.rmse;
  out.t_rel_percent = result.kitti.t_rel_percent;
  out.r_rel_deg_per_100m = result.kitti.r_rel_deg_per_100m;
  out.pose_coverage = static_cast<double>(result.association.size()) / static_cast<double>(std::max<std::size_t>(run.frames, 1));
  out.path_length_m = result.distance_m.empty() ? 0.0 : result.distance_m.back();
  for (const auto& [group, stats] : f2f->translation_by_label) {
    out.by_label[group] = {stats.mean, f2f->rotation_by_label.at(group).mean};
  }
  return result;
}

/// Trajectories, error over distance and (with measurements) the fusion-mask summaries.
report::RunFigureData runFigures(const RunSpec& run, const RunRecord& record, const Sequence& sequence,
                                 const Trajectory& ground_truth, const evaluation::EvaluationResult& result) {
  report::RunFigureData figures;
  for (std::size_t i = 0; i < result.association.size(); ++i) {
    figures.p_W_gt.push_back(result.association.T_W_B_gt[i].translation());
    figures.p_W_est.push_back(result.T_W_B_est_aligned[i].translation());
  }
  const evaluation::Metric* f2f = result.find("frame_to_frame");
  figures.pair_distance_m = f2f->distance_m;
  figures.pair_translation_error = f2f->translation;
  if (record.has_measurements && std::filesystem::exists(run.dir / "measurements.csv")) {
    evaluation::MaskAnalysisOptions mask_options;
    mask_options.association.estimate_time_offset_ns = sequence.cameras.front().calibration.time_offset_ns;
    std::vector<FrameLabel> camera_labels;
    if (run.degradation) camera_labels = readLabelsCsv(run.dir / "labels.csv");
    figures.masks = evaluation::analyzeMasks(evaluation::readRelativePoseCsv(run.dir / "measurements.csv"),
                                             camera_labels, ground_truth, mask_options);
    figures.masks->measurements.clear();  // the report needs the summaries only
    figures.masks->masks.clear();
    figures.masks->motions.clear();
  }
  return figures;
}

}  // namespace

report::ComparisonRun scoreRun(const RunSpec& run, const RunRecord& record, const Experiment& experiment,
                               const PreparedDataset& dataset, const Trajectory& ground_truth, bool keep_figures) {
  report::ComparisonRun out;
  out.dataset = run.dataset;
  out.condition = run.condition;
  out.estimator = run.estimator;
  out.seed = run.seed;
  if (record.diagnostics.is_object()) {
    out.resets = record.diagnostics.value("failures", std::size_t{0});
    out.frames_textureless = record.diagnostics.value("frames_textureless", std::size_t{0});
  }
  out.reset_reasons = resetReasons(record.diagnostics);
  out.started = record.started;
  if (record.started_after_s) out.started_after_s = *record.started_after_s;
  if (!record.ok) {
    out.reason = record.reason;
    return out;
  }
  try {
    const Sequence& sequence = *dataset.sequence;
    const evaluation::EvaluationResult result = evaluateRun(run, experiment, sequence, ground_truth, out);
    const Verdict verdict = judgeRun({out.pose_coverage, out.ate_rmse_m, out.path_length_m, out.resets,
                                      cameraSpanSeconds(sequence), out.reset_reasons},
                                     experiment.failure);
    out.ok = verdict.status != RunStatus::kFail;
    out.reason = verdict.reason;
    if (keep_figures && out.ok) out.figures = runFigures(run, record, sequence, ground_truth, result);
  } catch (const std::exception& e) {
    out.ok = false;
    out.reason = std::string("evaluation failed: ") + e.what();
    out.figures.reset();
  }
  return out;
}

}  // namespace ssf::experiment
