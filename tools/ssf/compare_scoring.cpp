#include "compare_scoring.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>

#include <nlohmann/json.hpp>

#include "compare_baselines.h"
#include "ssf/datasets/trajectory.h"
#include "ssf/evaluation/evaluate.h"
#include "ssf/evaluation/mask_analysis.h"
#include "ssf/evaluation/relative_pose_csv.h"

namespace ssf::cli {
namespace {

std::string percent(double fraction) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.0f %%", 100.0 * fraction);
  return text;
}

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
  if (!record.ok) {
    out.reason = record.reason;
    return out;
  }
  try {
    const Sequence& sequence = *dataset.sequence;
    const TimestampNs td = sequence.cameras.front().calibration.time_offset_ns;
    const Trajectory estimate = readTrajectory(run.dir / "trajectory.tum", TrajectoryFormat::kTum);
    std::optional<std::vector<FrameLabel>> labels;
    if (run.degradation) {
      // Labels are stamped on the camera clock; the evaluation pairs on the IMU clock.
      labels = readLabelsCsv(run.dir / "labels.csv");
      for (FrameLabel& l : *labels) l.t_ns += td;
    }
    evaluation::EvaluationOptions options = experiment.evaluation;
    options.association.estimate_time_offset_s = nsToSeconds(td);
    const evaluation::EvaluationResult result = evaluation::evaluate(ground_truth, estimate, options, labels);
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
    out.ok = true;
    if (out.pose_coverage < experiment.failure.min_pose_coverage) {
      out.ok = false;
      out.reason = "lost track: poses for " + percent(out.pose_coverage) + " of the frames";
    } else if (!std::isfinite(out.ate_rmse_m) ||
               out.ate_rmse_m > experiment.failure.max_ate_over_path * std::max(out.path_length_m, 1.0)) {
      char text[160];
      std::snprintf(text, sizeof(text), "diverged: ATE RMSE %.2f m over a %.1f m path", out.ate_rmse_m, out.path_length_m);
      out.ok = false;
      out.reason = text;
    } else if (const std::string why = resetFailure(out.resets, cameraSpanSeconds(sequence), experiment.failure);
               !why.empty()) {
      out.ok = false;
      out.reason = why + (out.reset_reasons.empty() ? "" : ": " + out.reset_reasons);
    }
    if (keep_figures && out.ok) {
      report::RunFigureData figures;
      for (std::size_t i = 0; i < result.association.size(); ++i) {
        figures.p_W_gt.push_back(result.association.T_W_B_gt[i].translation());
        figures.p_W_est.push_back(result.T_W_B_est_aligned[i].translation());
      }
      figures.pair_distance_m = f2f->distance_m;
      figures.pair_translation_error = f2f->translation;
      if (record.has_measurements && std::filesystem::exists(run.dir / "measurements.csv")) {
        evaluation::MaskAnalysisOptions mask_options;
        mask_options.association.estimate_time_offset_s = nsToSeconds(td);
        std::vector<FrameLabel> camera_labels;
        if (run.degradation) camera_labels = readLabelsCsv(run.dir / "labels.csv");
        figures.masks = evaluation::analyzeMasks(evaluation::readRelativePoseCsv(run.dir / "measurements.csv"),
                                                 camera_labels, ground_truth, mask_options);
        figures.masks->measurements.clear();  // the report needs the summaries only
        figures.masks->masks.clear();
        figures.masks->motions.clear();
      }
      out.figures = std::move(figures);
    }
  } catch (const std::exception& e) {
    out.ok = false;
    out.reason = std::string("evaluation failed: ") + e.what();
    out.figures.reset();
  }
  return out;
}

}  // namespace ssf::cli
