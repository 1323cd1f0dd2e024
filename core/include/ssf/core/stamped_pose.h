#pragma once
// A trajectory as estimators produce it and evaluation consumes it.
#include <vector>

#include "ssf/core/se3.h"
#include "ssf/core/time.h"

namespace ssf {

struct StampedPose {
  TimestampNs t_ns = 0;
  SE3 T_W_B;  ///< pose of the tracked frame in the trajectory's world frame
};

using Trajectory = std::vector<StampedPose>;

}  // namespace ssf
