#pragma once
// The feature front-end interface: a frame in, persistent track ids and undistorted
// normalized image coordinates (the point (x, y, 1) in the camera frame up to scale)
// out. The estimators take any such function (the KLT tracker of ssf::frontends is
// one), which keeps them free of OpenCV and of any tracker.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "ssf/core/image.h"
#include "ssf/core/time.h"

namespace ssf {

struct FrameInput {
  TimestampNs t_ns = 0;     ///< [ns] camera clock
  std::size_t index = 0;    ///< index in the clean sequence (labels refer to it)
  Image image;              ///< empty when the frame is missing
};

struct FeatureObservation {
  std::uint64_t id = 0;                          ///< track id, unique for the track's lifetime
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();  ///< undistorted normalized coordinates (z = 1) [-]
};

using FrameObservations = std::vector<FeatureObservation>;

/// Turns a present frame into observations with track ids. Called for every frame with
/// an image, also before an estimator is initialized, so tracks persist.
using FeatureFrontend = std::function<FrameObservations(const FrameInput&)>;

}  // namespace ssf
