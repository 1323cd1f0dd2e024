#pragma once
// The ground-truth body state at any time inside the ground truth's span, for
// ground-truth initialization of an estimator (benchmarking only): pose by
// SE3::interpolateDecoupled, velocity and biases linearly between the bracketing
// samples. A source without velocities (e.g. poses only) gets the finite
// difference of the bracketing positions; absent biases are zero.
#include <optional>
#include <vector>

#include "ssf/datasets/sequence.h"
#include "ssf/estimator/imu_state.h"

namespace ssf {

/// nullopt when `t_ns` lies outside [first, last] ground-truth time or the ground
/// truth is empty. The returned state has t_ns = `t_ns`.
std::optional<ImuState> groundTruthStateAt(const std::vector<GroundTruthState>& ground_truth, TimestampNs t_ns);

}  // namespace ssf
