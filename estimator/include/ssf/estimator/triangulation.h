#pragma once
// Multi-view triangulation of one point from calibrated bearings.
//
// 1. Linear initialization: the point closest (least squares) to every ray,
//    sum_i (I - b_i b_i^T) (p - c_i) = 0, with b_i the unit bearing in W and c_i
//    the camera centre. The 3x3 system's condition number rejects near-parallel rays.
// 2. Gauss-Newton (Levenberg-Marquardt damped) on the inverse-depth parameters
//    (alpha, beta, rho) = (x/z, y/z, 1/z) of the point in the anchor camera (the
//    first observation), minimizing the normalized-coordinate reprojection error.
// 3. Checks: depth in every camera inside [min_depth, max_depth].
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ssf/core/se3.h"

namespace ssf {

struct TriangulationOptions {
  double min_depth_m = 0.2;          ///< nearest accepted depth in any observing camera [m]
  double max_depth_m = 60.0;         ///< farthest accepted depth in any observing camera [m]
  double max_condition = 1e4;        ///< largest condition number of the linear system [-]
  int max_iterations = 10;           ///< Gauss-Newton iterations [-]
  double convergence_step = 1e-9;    ///< stop when the parameter step norm falls below this [-]
  double max_rms_residual = 0.02;    ///< reject when the final RMS residual exceeds this [normalized units]
};

/// One view of the point: the camera pose and the normalized image coordinates.
struct CameraObservation {
  SE3 T_W_C;                                      ///< camera -> world
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();   ///< undistorted normalized coordinates [-]
};

enum class TriangulationStatus { kOk, kTooFewViews, kIllConditioned, kBadDepth, kNotConverged, kLargeResidual };

struct TriangulationResult {
  TriangulationStatus status = TriangulationStatus::kTooFewViews;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();   ///< the point in W [m]
  double condition = 0.0;                          ///< of the linear system [-]
  double rms_residual = 0.0;                       ///< after refinement [normalized units]
  int iterations = 0;

  bool ok() const { return status == TriangulationStatus::kOk; }
};

std::string toString(TriangulationStatus status);

/// Linear initialization followed by inverse-depth Gauss-Newton refinement.
TriangulationResult triangulate(const std::vector<CameraObservation>& views, const TriangulationOptions& options = {});

}  // namespace ssf
