#include "ssf/estimator/msckf_consistency_monitor.h"

#include <algorithm>
#include <cstdio>

#include "ssf/core/chi_square.h"

namespace ssf {

MsckfConsistencyMonitor::MsckfConsistencyMonitor(MsckfConsistencyOptions options) : options_(options) {}

MsckfConsistencyWindow MsckfConsistencyMonitor::window() const {
  MsckfConsistencyWindow w;
  for (const Frame& f : frames_) {
    w.nis += f.stats.nis_used;
    w.dof += f.stats.nis_dof;
    w.used += f.stats.used;
    w.rejected += f.stats.rejected;
  }
  if (!frames_.empty()) w.span_s = nsToSeconds(frames_.back().t_ns - frames_.front().t_ns);
  return w;
}

std::optional<std::string> MsckfConsistencyMonitor::add(TimestampNs t_cam_ns, const MsckfUpdateStatistics& frame) {
  if (!options_.enabled) return std::nullopt;
  if (frame.used + frame.rejected > 0) frames_.push_back({t_cam_ns, frame});
  while (!frames_.empty() && nsToSeconds(t_cam_ns - frames_.front().t_ns) > options_.window_s) frames_.pop_front();
  const MsckfConsistencyWindow w = window();
  char text[200];
  if (w.dof >= options_.min_dof) {
    const double limit = chiSquareQuantile(1.0 - options_.nis_false_alarm, static_cast<int>(w.dof));
    if (w.nis > limit) {
      std::snprintf(text, sizeof(text), "innovations inconsistent: NIS %.0f over %.0f dof in %.1f s (chi-square limit %.0f)", w.nis,
                    w.dof, w.span_s, limit);
      return std::string(text);
    }
    if (options_.max_nis_ratio > 0.0 && static_cast<int>(reference_.size()) >= options_.min_reference_frames) {
      std::vector<double> sorted = reference_;
      const auto middle = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
      std::nth_element(sorted.begin(), middle, sorted.end());
      const double median = *middle;
      if (w.nisPerDof() > options_.max_nis_ratio * median) {
        std::snprintf(text, sizeof(text), "innovations inconsistent: NIS/dof %.3f in %.1f s is %.1fx the run's median %.3f (limit %.1fx)",
                      w.nisPerDof(), w.span_s, w.nisPerDof() / median, median, options_.max_nis_ratio);
        return std::string(text);
      }
    }
    if (frame.used + frame.rejected > 0) reference_.push_back(w.nisPerDof());
    // Bounded cost on long runs: the median of the most recent 4096 to 8192 windows.
    if (reference_.size() > 8192) reference_.erase(reference_.begin(), reference_.begin() + 4096);
  }
  const int gated = w.used + w.rejected;
  if (gated >= options_.min_gated && w.rejectedShare() > options_.max_rejected_share) {
    std::snprintf(text, sizeof(text), "gate rejected %d of %d features in %.1f s (limit %.0f %%)", w.rejected, gated, w.span_s,
                  100.0 * options_.max_rejected_share);
    return std::string(text);
  }
  return std::nullopt;
}

}  // namespace ssf
