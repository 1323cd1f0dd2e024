#pragma once
// What a feature front end hands the MSCKF for one frame: persistent track ids
// and undistorted normalized image coordinates (the point (x, y, 1) in the camera
// frame up to scale). Keeps the filter free of OpenCV and of any tracker.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace ssf {

struct FeatureObservation {
  std::uint64_t id = 0;                          ///< track id, unique for the track's lifetime
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();  ///< undistorted normalized coordinates (z = 1) [-]
};

using FrameObservations = std::vector<FeatureObservation>;

}  // namespace ssf
