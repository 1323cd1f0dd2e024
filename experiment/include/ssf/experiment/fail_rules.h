#pragma once
// The Fail rules of a comparison: when a finished run counts as Fail (lost track,
// diverged, re-initialized too often), when it is only "degraded" (it reset, but within
// the rate), else ok. Pure functions of a run's scores, so the thresholds can be tested
// exactly without running anything.
#include <cstddef>
#include <string>

namespace ssf::experiment {

struct FailureCriteria {
  double min_pose_coverage = 0.9;      ///< [0, 1] fewer frames with a pose than this fraction: Fail
  double max_ate_over_path = 0.5;      ///< [-] ATE RMSE above this fraction of the path length: Fail (diverged)
  /// [1/min] more re-initializations than this per minute of sequence (one is always
  /// allowed in a shorter one): Fail; fewer but any: the run is "degraded", marked in
  /// every table and listed with the estimator's reasons.
  double max_resets_per_minute = 1.0;
};

/// What the rules look at of an evaluated run.
struct RunScores {
  double pose_coverage = 0.0;  ///< [0, 1] frames with an associated pose
  double ate_rmse_m = 0.0;     ///< [m] after alignment
  double path_length_m = 0.0;  ///< [m] ground-truth path over the associated poses
  std::size_t resets = 0;      ///< re-initializations the estimator recovered from
  double span_s = 0.0;         ///< [s] first to last camera frame
  std::string reset_reasons;   ///< the estimator's words for them ("; "-joined), may be empty
};

enum class RunStatus { kOk, kDegraded, kFail };

struct Verdict {
  RunStatus status = RunStatus::kOk;
  std::string reason;  ///< why it failed; empty unless kFail
};

/// The first rule a run breaks, in order: pose coverage, ATE over the path (at least
/// 1 m of path; a non-finite ATE always fails), resets per minute. A run that breaks
/// none but reset is kDegraded.
Verdict judgeRun(const RunScores& scores, const FailureCriteria& failure);

/// "re-initialized 3 times in 20.0 s (more than 1 per minute)" when `resets` over a
/// sequence of `span_s` seconds break `failure`'s rule (at most max_resets_per_minute per
/// minute, one always allowed in a shorter sequence), else "".
std::string resetFailure(std::size_t resets, double span_s, const FailureCriteria& failure);

}  // namespace ssf::experiment
