#pragma once
// The results of a side-by-side comparison (`ssf compare`) as plain data: which
// datasets, conditions and estimators, and one entry per run with its scores and
// what the figures need. comparison_report.h turns it into the paper-style report.
// No timings here on purpose: the report must be identical when rerun.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "ssf/evaluation/frame_relative_error.h"
#include "ssf/evaluation/mask_analysis.h"

namespace ssf::report {

struct ComparisonDataset {
  std::string name;         ///< e.g. "car"
  std::string profile;      ///< car | mav | handheld | a label for real folders
  std::string description;  ///< one line (seed, duration, frames, path length)
};

struct ComparisonCondition {
  std::string name;         ///< "normal", "vision", "all", "occlusion", ...
  std::string description;
  bool clean = false;       ///< no degradation
  bool single_kind = false; ///< one degradation kind alone (paper Table 1 columns)
  /// Non-empty: a point of the intensity sweep of this name (robustness curves); such
  /// conditions appear in the sweep's figure and table and in the failure list only.
  std::string sweep = {};
  double intensity = 0.0;   ///< the sweep's x value (e.g. the event rate, 0..1)
  std::string intensity_label = {};  ///< its axis label (e.g. "event rate of occlusion")
};

/// One row of the report's tables: an estimator, or with several starts (ComparisonInput::starts)
/// an estimator started one way ("msckf (auto start)").
struct ComparisonEstimator {
  std::string label;
  std::string family;       ///< "classical", "learned" or "hybrid"
  std::string name = {};    ///< registered estimator name (e.g. "neural-vo"); empty = unknown
  std::string start = {};   ///< with several starts: this row's ("auto"); empty with one
  std::string base_label = {};  ///< with several starts: the estimator's own label ("msckf")
};

/// What one run's figures need (kept for the first seed of each cell only).
struct RunFigureData {
  std::vector<Eigen::Vector3d> p_W_gt;         ///< associated ground-truth positions
  std::vector<Eigen::Vector3d> p_W_est;        ///< aligned estimate positions, same length
  std::vector<double> pair_distance_m;         ///< per frame pair: ground-truth path length at its end [m]
  std::vector<double> pair_translation_error;  ///< per frame pair: |t| error [m] (paper metric)
  std::optional<evaluation::MaskAnalysis> masks;  ///< when the estimator wrote per-frame measurements
};

struct ComparisonRun {
  std::size_t dataset = 0;     ///< index into ComparisonInput::datasets
  std::size_t condition = 0;   ///< index into conditions
  std::size_t estimator = 0;   ///< index into estimators
  std::uint64_t seed = 0;
  bool ok = false;
  std::string reason;          ///< why it failed
  double t_mae_m = 0.0;        ///< paper metric: mean |per-frame relative translation error| [m]
  double r_mae_deg = 0.0;      ///< mean per-frame relative rotation error [deg]
  double ate_rmse_m = 0.0;     ///< ATE RMSE after alignment [m]
  double t_rel_percent = 0.0;  ///< KITTI [%], NaN when the path is too short
  double r_rel_deg_per_100m = 0.0;  ///< KITTI [deg/100 m]
  double pose_coverage = 0.0;  ///< [0, 1] frames with an associated pose
  double path_length_m = 0.0;  ///< [m] ground-truth path over the associated poses
  std::size_t resets = 0;      ///< estimator failure events it recovered from (re-initializations)
  std::string reset_reasons;   ///< what the estimator said when it reset (distinct, "; "-joined)
  std::size_t frames_textureless = 0;  ///< frames with no usable texture it was fed (blank images: a warning)
  std::string started = {};    ///< how it started: static | dynamic | ground-truth; empty = never
  double started_after_s = std::numeric_limits<double>::quiet_NaN();  ///< [s] after the first frame; NaN = never
  /// Degradation group ("clean", "occlusion", ...) -> (t MAE [m], r MAE [deg]).
  std::map<std::string, std::pair<double, double>> by_label;
  std::optional<RunFigureData> figures;
  /// The paper's per-frame relative pose error at the camera frame times, missing
  /// frames counted (evaluation/frame_relative_error.h); set whenever the trajectory
  /// was evaluated, also when the failure criteria then failed the run.
  std::optional<evaluation::FrameRelativeErrorSummary> frame_errors;
};

/// A baseline computed from the (degraded) dataset itself, no estimator
/// (evaluation/frame_baselines.h), on one dataset x condition x seed.
struct ComparisonBaseline {
  std::size_t dataset = 0;     ///< index into ComparisonInput::datasets
  std::size_t condition = 0;   ///< index into conditions
  std::uint64_t seed = 0;      ///< degradation seed (clean conditions: the first seed)
  std::string name;            ///< "constant velocity (oracle)", "gyro integration"
  evaluation::FrameRelativeErrorSummary errors;
};

struct ComparisonInput {
  std::string title = "Side-by-side comparison";
  std::vector<std::string> notes;  ///< paragraphs under the title (experiment, initialization, alignment)
  std::vector<ComparisonDataset> datasets;
  std::vector<ComparisonCondition> conditions;
  std::vector<ComparisonEstimator> estimators;
  /// The starts when the experiment asks for several (estimators then hold one row per
  /// estimator and start, and the report has a Starts section); empty with one start.
  std::vector<std::string> starts;
  std::vector<std::pair<std::string, std::string>> skipped_estimators;  ///< (name, why)
  std::vector<std::pair<std::string, std::string>> skipped_datasets;    ///< (name, why)
  std::vector<ComparisonRun> runs;
  std::vector<ComparisonBaseline> baselines;  ///< per-frame baselines (empty: the per-frame table shows estimators only)
};

/// "classical" (msckf, imu-dead-reckoning, optimizer-classical), "hybrid" (hybrid-*,
/// msckf-learned, optimizer-full), "learned" (neural-*), else "other".
std::string estimatorFamily(const std::string& name);

}  // namespace ssf::report
