#pragma once
// Reprojection of the window's tracks (private to ssf::optimizer): one definition of a
// track view's factor and residual for the solve, the χ² gate and the outlier check.
#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

#include "sliding_window_state.h"
#include "ssf/estimator/optimizer/reprojection_factor.h"

namespace ssf::optimizer {

/// Views are a track's observations o >= 1, each reprojected from its anchor (o = 0).
class TrackReprojection {
 public:
  /// noise_std in normalized units (pixel std / focal length).
  TrackReprojection(const WindowFrames& window, const SE3& T_B_C, double noise_std);

  std::unique_ptr<InverseDepthReprojectionFactor> factor(const WindowTrack& track, std::size_t o) const;
  /// The factor's parameter blocks: anchor pose, view pose, inverse depth.
  std::vector<double*> blocks(WindowTrack& track, std::size_t o) const;
  /// The whitened residual at the window's current state; nullopt where it cannot be evaluated.
  std::optional<Eigen::Vector2d> residual(const WindowTrack& track, std::size_t o) const;

 private:
  const WindowFrames& window_;
  const SE3& T_B_C_;
  double noise_std_;
};

}  // namespace ssf::optimizer
