// Gating after a first solve, then one re-solve: tracks and frames whose reprojection fails
// a χ² test lose their observations, IMU windows the other factors contradict are
// down-weighted like a bridged hole. In hybrid mode only the IMU gate runs (the learned
// poses expose a misaligned, shifted or biased IMU window).
#include <algorithm>
#include <limits>
#include <unordered_map>
#include <unordered_set>

#include "sliding_window_problem.h"
#include "sliding_window_tracks.h"
#include "ssf/core/chi_square.h"
#include "ssf/estimator/optimizer/sliding_window_estimator.h"

namespace ssf::optimizer {
namespace {

struct TrackViewChi2 {
  std::uint64_t id = 0;
  std::vector<std::pair<std::uint64_t, double>> views;   ///< (frame id, whitened r²), non-anchor views
};

struct WindowViewChi2 {
  std::vector<TrackViewChi2> tracks;
  std::unordered_map<std::uint64_t, std::pair<int, int>> per_frame;   ///< frame id -> (failing, total)
};

/// Every view of the tracks in the last solve, and per frame how many fail the 2-dof test.
WindowViewChi2 viewChi2(const std::unordered_map<std::uint64_t, WindowTrack>& tracks,
                        const TrackReprojection& reprojection, double view_threshold) {
  WindowViewChi2 chi2;
  for (const auto& [id, track] : tracks) {
    if (!track.in_problem) continue;
    TrackViewChi2 entry{id, {}};
    for (std::size_t o = 1; o < track.observations.size(); ++o) {
      const std::uint64_t frame_id = track.observations[o].first;
      const std::optional<Eigen::Vector2d> r = reprojection.residual(track, o);
      const double r2 = r && r->allFinite() ? r->squaredNorm() : std::numeric_limits<double>::infinity();
      entry.views.emplace_back(frame_id, r2);
      auto& counts = chi2.per_frame[frame_id];
      counts.first += r2 > view_threshold ? 1 : 0;
      ++counts.second;
    }
    chi2.tracks.push_back(std::move(entry));
  }
  return chi2;
}

/// Frames most of whose observations fail: the frame, not its tracks, is wrong.
std::unordered_set<std::uint64_t> framesMostlyFailing(
    const std::unordered_map<std::uint64_t, std::pair<int, int>>& per_frame, const VisualResidualOptions& visual) {
  std::unordered_set<std::uint64_t> frames;
  for (const auto& [frame_id, counts] : per_frame) {
    if (counts.second >= visual.frame_min_tracks && counts.first > visual.frame_outlier_fraction * counts.second) {
      frames.insert(frame_id);
    }
  }
  return frames;
}

/// The track's χ² over its views outside dropped frames passes (dof 2·views − 1: the depth is estimated).
bool trackPasses(const TrackViewChi2& track, const std::unordered_set<std::uint64_t>& dropped_frames,
                 double confidence) {
  double chi2 = 0.0;
  int views = 0;
  for (const auto& [frame_id, r2] : track.views) {
    if (dropped_frames.count(frame_id)) continue;
    chi2 += r2;
    ++views;
  }
  if (views == 0) return true;
  return !(chi2 > chiSquareQuantile(confidence, 2 * views - 1 > 0 ? 2 * views - 1 : 1));
}

/// Removes the frame's observation from every track (a new anchor is triangulated again).
void dropFrameObservations(std::unordered_map<std::uint64_t, WindowTrack>& tracks, std::uint64_t frame_id) {
  for (auto it = tracks.begin(); it != tracks.end();) {
    auto& obs = it->second.observations;
    const auto at = std::find_if(obs.begin(), obs.end(), [&](const auto& o) { return o.first == frame_id; });
    if (at != obs.end()) {
      if (at == obs.begin()) it->second.has_depth = false;
      obs.erase(at);
    }
    it = obs.empty() ? tracks.erase(it) : std::next(it);
  }
}

/// (window index, whitened r²) of every IMU factor the IMU measured; r² infinite where it fails to evaluate.
std::vector<std::pair<std::size_t, double>> imuFactorChi2(const WindowFrames& window) {
  std::vector<std::pair<std::size_t, double>> chi2;
  for (std::size_t k = 1; k < window.size(); ++k) {
    const WindowFrame& prev = *window[k - 1];
    const WindowFrame& frame = *window[k];
    if (frame.imu_gap || frame.imu_gated || !frame.imu_factor) continue;
    const double* params[] = {prev.pose.data(), prev.speed_bias.data(), frame.pose.data(), frame.speed_bias.data()};
    Eigen::Matrix<double, 15, 1> r;
    chi2.emplace_back(k, frame.imu_factor->Evaluate(params, r.data(), nullptr) && r.allFinite()
                             ? r.squaredNorm() : std::numeric_limits<double>::infinity());
  }
  return chi2;
}

double medianChi2(const std::vector<std::pair<std::size_t, double>>& chi2) {
  std::vector<double> values;
  for (const auto& entry : chi2) values.push_back(entry.second);
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2), values.end());
  return values[values.size() / 2];
}

}  // namespace

std::optional<std::string> SlidingWindowEstimator::solveGated(std::size_t observed_features,
                                                              WindowResiduals& residuals) {
  try {
    SolveResult result = solve(residuals);
    if (gateAfterSolve(result)) {
      residuals.clear();
      result = solve(residuals);
      ++stats_.resolves;
    }
    if (std::optional<std::string> failure = checkState()) return failure;
    return checkSolve(result, observed_features);
  } catch (const std::exception& e) {
    return std::string("solver exception: ") + e.what();
  }
}

bool SlidingWindowEstimator::gateAfterSolve(const SolveResult& result) {
  // A state that fails its health check is recovered from, not gated.
  if (usesVisual()) return options_.visual.chi2_gating && result.features > 0 && !checkState() && gateVisual();
  return !checkState() && gateImu();
}

bool SlidingWindowEstimator::gateImu() {
  if (!(options_.imu_gate_ratio > 0.0 && window_.size() >= 5)) return false;
  const std::vector<std::pair<std::size_t, double>> chi2 = imuFactorChi2(window_);
  if (chi2.size() < 4) return false;
  // Both tests: far above the window's typical factor, and inconsistent with its own
  // covariance (the median alone is ~1e-3 when the IMU determines the new state).
  const double threshold = std::max(options_.imu_gate_ratio * medianChi2(chi2), imu_gate_chi2_);
  bool removed = false;
  for (const auto& [k, value] : chi2) {
    if (value <= threshold) continue;
    WindowFrame& frame = *window_[k];
    frame.imu_gated = true;
    frame.imu_loss = std::make_unique<ceres::ScaledLoss>(nullptr, options_.imu_gated_information_scale, ceres::TAKE_OWNERSHIP);
    ++stats_.gated_imu;
    removed = true;
  }
  return removed;
}

bool SlidingWindowEstimator::gateVisual() {
  const double view_threshold = chiSquareQuantile(options_.visual.chi2_confidence, 2);
  const WindowViewChi2 chi2 = viewChi2(tracks_, trackReprojection(), view_threshold);
  const std::unordered_set<std::uint64_t> dropped_frames = framesMostlyFailing(chi2.per_frame, options_.visual);
  bool removed = gateImu();
  for (const TrackViewChi2& track : chi2.tracks) {
    if (trackPasses(track, dropped_frames, options_.visual.chi2_confidence)) continue;
    outlier_ids_.insert(track.id);
    tracks_.erase(track.id);
    ++stats_.gated_tracks;
    removed = true;
  }
  for (std::uint64_t frame_id : dropped_frames) {
    ++stats_.gated_frames;
    removed = true;
    dropFrameObservations(tracks_, frame_id);
  }
  return removed;
}

}  // namespace ssf::optimizer
