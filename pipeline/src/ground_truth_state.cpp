#include "ssf/pipeline/ground_truth_state.h"

#include <algorithm>
#include <cstddef>

namespace ssf {
namespace {

Eigen::Vector3d lerp(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double alpha) { return a + alpha * (b - a); }

Eigen::Vector3d orZero(const std::optional<Eigen::Vector3d>& v) { return v ? *v : Eigen::Vector3d::Zero(); }

Eigen::Vector3d velocityOf(const GroundTruthState& a, const GroundTruthState& b, double alpha) {
  if (a.v_W && b.v_W) return lerp(*a.v_W, *b.v_W, alpha);
  if (b.t_ns == a.t_ns) return Eigen::Vector3d::Zero();
  return (b.T_W_B.translation() - a.T_W_B.translation()) / nsToSeconds(b.t_ns - a.t_ns);
}

}  // namespace

std::optional<ImuState> groundTruthStateAt(const std::vector<GroundTruthState>& ground_truth, TimestampNs t_ns) {
  if (ground_truth.empty() || t_ns < ground_truth.front().t_ns || t_ns > ground_truth.back().t_ns) return std::nullopt;
  // First sample at or after t; `a` the one before it (or the same at an exact hit).
  const auto after = std::lower_bound(ground_truth.begin(), ground_truth.end(), t_ns,
                                      [](const GroundTruthState& s, TimestampNs t) { return s.t_ns < t; });
  const GroundTruthState& b = *after;
  const GroundTruthState& a = (after == ground_truth.begin() || after->t_ns == t_ns) ? b : *(after - 1);
  const double alpha = b.t_ns == a.t_ns ? 0.0 : nsToSeconds(t_ns - a.t_ns) / nsToSeconds(b.t_ns - a.t_ns);

  ImuState state;
  state.t_ns = t_ns;
  const SE3 pose = SE3::interpolateDecoupled(a.T_W_B, b.T_W_B, alpha);
  state.q_W_B = pose.rotation();
  state.p_W_B = pose.translation();
  // At an exact hit a == b; use the neighbours for a finite-difference velocity.
  if (&a == &b && !(b.v_W)) {
    const std::size_t i = static_cast<std::size_t>(after - ground_truth.begin());
    const std::size_t lo = i > 0 ? i - 1 : i;
    const std::size_t hi = i + 1 < ground_truth.size() ? i + 1 : i;
    state.v_W = velocityOf(ground_truth[lo], ground_truth[hi], 0.0);
  } else {
    state.v_W = velocityOf(a, b, alpha);
  }
  state.gyro_bias = lerp(orZero(a.gyro_bias), orZero(b.gyro_bias), alpha);
  state.accel_bias = lerp(orZero(a.accel_bias), orZero(b.accel_bias), alpha);
  return state;
}

}  // namespace ssf
