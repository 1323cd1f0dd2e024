// The Fail rules (see fail_rules.h).
#include "ssf/experiment/fail_rules.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ssf::experiment {
namespace {

std::string percent(double fraction) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.0f %%", 100.0 * fraction);
  return text;
}

}  // namespace

Verdict judgeRun(const RunScores& s, const FailureCriteria& failure) {
  if (s.pose_coverage < failure.min_pose_coverage) {
    return {RunStatus::kFail, "lost track: poses for " + percent(s.pose_coverage) + " of the frames"};
  }
  // A short path still allows 1 m times the fraction, so a standing start is not "diverged".
  if (!std::isfinite(s.ate_rmse_m) || s.ate_rmse_m > failure.max_ate_over_path * std::max(s.path_length_m, 1.0)) {
    char text[160];
    std::snprintf(text, sizeof(text), "diverged: ATE RMSE %.2f m over a %.1f m path", s.ate_rmse_m, s.path_length_m);
    return {RunStatus::kFail, text};
  }
  if (const std::string why = resetFailure(s.resets, s.span_s, failure); !why.empty()) {
    return {RunStatus::kFail, why + (s.reset_reasons.empty() ? "" : ": " + s.reset_reasons)};
  }
  return {s.resets > 0 ? RunStatus::kDegraded : RunStatus::kOk, ""};
}

std::string resetFailure(std::size_t resets, double span_s, const FailureCriteria& failure) {
  const double allowed = failure.max_resets_per_minute * std::max(1.0, span_s / 60.0);
  if (static_cast<double>(resets) <= allowed) return "";
  char text[160];
  std::snprintf(text, sizeof(text), "re-initialized %zu times in %.1f s (more than %g per minute)", resets, span_s,
                failure.max_resets_per_minute);
  return text;
}

}  // namespace ssf::experiment
