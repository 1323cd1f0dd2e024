// The window's visual tracks: observations in, triangulation, the reprojection factors of
// the longest tracks, and the outlier check after a solve. The χ² gate is in
// sliding_window_gating.cpp; re-anchoring at marginalization in sliding_window_marginalization.cpp.
#include "sliding_window_tracks.h"

#include <algorithm>

#include "sliding_window_problem.h"
#include "ssf/estimator/optimizer/sliding_window_estimator.h"
#include "ssf/estimator/triangulation.h"

namespace ssf::optimizer {

TrackReprojection::TrackReprojection(const WindowFrames& window, const SE3& T_B_C, double noise_std)
    : window_(window), T_B_C_(T_B_C), noise_std_(noise_std) {}

std::unique_ptr<InverseDepthReprojectionFactor> TrackReprojection::factor(const WindowTrack& track,
                                                                          std::size_t o) const {
  return std::make_unique<InverseDepthReprojectionFactor>(track.observations.front().second,
                                                          track.observations[o].second, T_B_C_, noise_std_);
}

std::vector<double*> TrackReprojection::blocks(WindowTrack& track, std::size_t o) const {
  return {windowFrame(window_, track.observations.front().first).pose.data(),
          windowFrame(window_, track.observations[o].first).pose.data(), &track.inverse_depth};
}

std::optional<Eigen::Vector2d> TrackReprojection::residual(const WindowTrack& track, std::size_t o) const {
  const InverseDepthReprojectionFactor view(track.observations.front().second, track.observations[o].second, T_B_C_,
                                            noise_std_);
  const double* params[] = {windowFrame(window_, track.observations.front().first).pose.data(),
                            windowFrame(window_, track.observations[o].first).pose.data(), &track.inverse_depth};
  Eigen::Vector2d r;
  if (!view.Evaluate(params, r.data(), nullptr)) return std::nullopt;
  return r;
}

void SlidingWindowEstimator::addObservations(const WindowFrame& frame, const FrameObservations& observations) {
  for (const FeatureObservation& obs : observations) {
    if (outlier_ids_.count(obs.id) || !obs.xy.allFinite()) continue;
    tracks_[obs.id].observations.emplace_back(frame.id, obs.xy);
  }
  // Outlier ids that were not seen again have ended (track ids are never reused).
  if (!outlier_ids_.empty()) {
    std::unordered_set<std::uint64_t> seen;
    for (const FeatureObservation& obs : observations) {
      if (outlier_ids_.count(obs.id)) seen.insert(obs.id);
    }
    outlier_ids_ = std::move(seen);
  }
}

TrackReprojection SlidingWindowEstimator::trackReprojection() const {
  return TrackReprojection(window_, options_.T_B_C, options_.visual.pixel_noise_px / options_.visual.focal_length_px);
}

TriangulationStatus SlidingWindowEstimator::triangulateTrack(WindowTrack& track) {
  std::vector<CameraObservation> views;
  views.reserve(track.observations.size());
  for (const auto& [frame_id, xy] : track.observations) {
    views.push_back({windowFrame(window_, frame_id).T_W_B() * options_.T_B_C, xy});
  }
  const TriangulationResult result = triangulate(views, options_.visual.triangulation);
  if (!result.ok()) return result.status;
  const Eigen::Vector3d p_Ca = views.front().T_W_C.inverse() * result.p_W;
  if (!(p_Ca.z() > options_.visual.triangulation.min_depth_m)) return TriangulationStatus::kBadDepth;
  track.inverse_depth = 1.0 / p_Ca.z();
  track.has_depth = true;
  return TriangulationStatus::kOk;
}

std::vector<std::uint64_t> SlidingWindowEstimator::trackCandidates() const {
  std::vector<std::pair<std::size_t, std::uint64_t>> candidates;   // (length, id)
  for (const auto& [id, track] : tracks_) {
    if (static_cast<int>(track.observations.size()) >= options_.visual.min_track_length) {
      candidates.emplace_back(track.observations.size(), id);
    }
  }
  std::sort(candidates.begin(), candidates.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first > b.first : a.second < b.second;
  });
  std::vector<std::uint64_t> ids;
  ids.reserve(candidates.size());
  for (const auto& candidate : candidates) ids.push_back(candidate.second);
  return ids;
}

SlidingWindowEstimator::VisualFactorsAdded SlidingWindowEstimator::addVisualFactors(ProblemBuilder& builder) {
  for (auto& [id, track] : tracks_) track.in_problem = false;
  const TrackReprojection reprojection = trackReprojection();
  VisualFactorsAdded added;
  for (std::uint64_t id : trackCandidates()) {
    if (static_cast<int>(added.tracks) >= options_.visual.max_features) break;
    WindowTrack& track = tracks_.at(id);
    if (!track.has_depth) {
      const TriangulationStatus status = triangulateTrack(track);
      if (status == TriangulationStatus::kIllConditioned) ++added.low_parallax;
      if (status != TriangulationStatus::kOk && status != TriangulationStatus::kIllConditioned) ++added.unexplained;
      if (status != TriangulationStatus::kOk) continue;
    }
    // Every view must be valid at the start (in front of its camera): one invalid residual
    // at the initial point would fail the whole solve.
    bool valid = true;
    for (std::size_t o = 1; o < track.observations.size() && valid; ++o) {
      const std::optional<Eigen::Vector2d> r = reprojection.residual(track, o);
      valid = r && r->allFinite();
    }
    if (!valid) {
      ++added.unexplained;
      track.has_depth = false;   // re-triangulated at the next solve
      continue;
    }
    track.in_problem = true;
    ++added.tracks;
    for (std::size_t o = 1; o < track.observations.size(); ++o) {
      builder.addOwned(reprojection.factor(track, o), visual_loss_.get(), reprojection.blocks(track, o), id, true);
    }
  }
  return added;
}

void SlidingWindowEstimator::rejectOutlierTracks() {
  const TrackReprojection reprojection = trackReprojection();
  const double threshold = options_.visual.outlier_threshold_px / options_.visual.pixel_noise_px;  // whitened
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    const WindowTrack& track = it->second;
    bool outlier = false;
    if (track.in_problem) {
      outlier = !(track.inverse_depth > 0.0) || 1.0 / track.inverse_depth < options_.visual.triangulation.min_depth_m;
      for (std::size_t o = 1; o < track.observations.size() && !outlier; ++o) {
        const std::optional<Eigen::Vector2d> r = reprojection.residual(track, o);
        outlier = !r || r->norm() > threshold;
      }
    }
    if (outlier) {
      outlier_ids_.insert(it->first);
      ++stats_.outlier_tracks;
      it = tracks_.erase(it);
    } else {
      ++it;
    }
  }
}

}  // namespace ssf::optimizer
