// Marginalizing the oldest window frame into the prior (marginalization.h), with the tracks
// anchored there when visual.marginalize_features; the other tracks move their anchor.
#include <algorithm>

#include "sliding_window_problem.h"
#include "sliding_window_state.h"
#include "ssf/estimator/optimizer/sliding_window_estimator.h"

namespace ssf::optimizer {

void SlidingWindowEstimator::marginalizeOldest(const std::vector<WindowResidual>& residuals) {
  const bool with_features = usesVisual() && options_.visual.marginalize_features;
  std::unordered_set<std::uint64_t> marginalized_tracks;
  std::unique_ptr<MarginalizationPrior> prior = marginalizedPrior(residuals, with_features, marginalized_tracks);
  ++stats_.marginalizations;
  const bool prior_ok = prior != nullptr;
  if (!prior_ok) ++stats_.marginalization_fallbacks;
  prior_ = std::move(prior);
  // Consumed tracks: their observations so far are in the prior; new ones start a new segment.
  for (std::uint64_t id : marginalized_tracks) tracks_.erase(id);
  dropOldestFrame(with_features);
  // Keep the gauge fixed: a fresh prior on the new first frame from the (inflated) initial stds.
  if (!prior_ok) fixGauge(*window_.front(), options_.failure.reinit_std_inflation, false);
}

std::unique_ptr<MarginalizationPrior> SlidingWindowEstimator::marginalizedPrior(
    const std::vector<WindowResidual>& residuals, bool with_features,
    std::unordered_set<std::uint64_t>& marginalized_tracks) {
  WindowFrame& oldest = *window_.front();
  Marginalizer marginalizer;
  for (auto& frame : window_) marginalizer.setPoseBlock(frame->pose.data());
  std::vector<double*> dropped = {oldest.pose.data(), oldest.speed_bias.data()};
  if (usesLearnedBias()) dropped.push_back(oldest.learned_bias.data());
  for (const WindowResidual& residual : residuals) {
    const bool touches = std::any_of(residual.blocks.begin(), residual.blocks.end(), [&](const double* block) {
      return block == oldest.pose.data() || block == oldest.speed_bias.data() || block == oldest.learned_bias.data();
    });
    // The old prior always joins: its information carries over into the new one.
    if (!touches && residual.cost != prior_.get()) continue;
    if (residual.visual) {
      // Only tracks anchored here touch this pose (the anchor is the first window observation),
      // and only those that survived the outlier check.
      if (!with_features || !tracks_.count(residual.track_id)) continue;
      if (marginalized_tracks.insert(residual.track_id).second) dropped.push_back(residual.blocks[2]);
    }
    marginalizer.addResidualBlock(residual.cost, residual.loss, residual.blocks);
  }
  // The marginalized tracks' observations in later frames go into the prior with them.
  try {
    MarginalizationOptions marginalization_options;
    marginalization_options.eigenvalue_epsilon = options_.marginalization_eigenvalue_epsilon;
    LinearPrior prior = marginalizer.marginalize(dropped, marginalization_options);
    if (!prior.blocks.empty() && prior.J.allFinite() && prior.r0.allFinite()) {
      return std::make_unique<MarginalizationPrior>(std::move(prior));
    }
  } catch (const std::exception&) {
    // As an empty prior: the caller falls back to the gauge prior.
  }
  return nullptr;
}

void SlidingWindowEstimator::dropOldestFrame(bool features_marginalized) {
  const WindowFrame& oldest = *window_.front();
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    WindowTrack& track = it->second;
    if (track.observations.empty() || track.observations.front().first != oldest.id) {
      ++it;
      continue;
    }
    if (track.has_depth && !features_marginalized && track.observations.size() > 1) {
      reanchorTrack(track, oldest);
    } else {
      track.has_depth = false;
    }
    track.observations.erase(track.observations.begin());
    it = track.observations.empty() ? tracks_.erase(it) : std::next(it);
  }
  window_.pop_front();
}

void SlidingWindowEstimator::reanchorTrack(WindowTrack& track, const WindowFrame& oldest) const {
  // The point is kept (consistent: the old anchor's observation is dropped, not counted twice).
  const Eigen::Vector3d b(track.observations.front().second.x(), track.observations.front().second.y(), 1.0);
  const SE3 T_W_Ca = oldest.T_W_B() * options_.T_B_C;
  const Eigen::Vector3d p_W = T_W_Ca * (b / track.inverse_depth);
  const SE3 T_W_Cn = windowFrame(window_, track.observations[1].first).T_W_B() * options_.T_B_C;
  const double z = (T_W_Cn.inverse() * p_W).z();
  track.has_depth = z > options_.visual.triangulation.min_depth_m;
  if (track.has_depth) track.inverse_depth = 1.0 / z;
}

}  // namespace ssf::optimizer
