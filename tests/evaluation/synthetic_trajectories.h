#pragma once
// Small deterministic trajectories for the evaluation tests.
#include <cmath>
#include <random>
#include <vector>

#include "ssf/core/se3.h"
#include "ssf/core/so3.h"

namespace ssf::test {

inline Eigen::Matrix3d rotZ(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }
inline Eigen::Matrix3d rotX(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix(); }

/// A 3-D, non-planar wiggly loop (about 10 m across), `n` poses, orientation varying.
inline std::vector<SE3> wigglyTrajectory(std::size_t n) {
  std::vector<SE3> poses;
  for (std::size_t k = 0; k < n; ++k) {
    const double s = 0.05 * static_cast<double>(k);
    const Eigen::Vector3d p(5.0 * std::cos(s), 3.0 * std::sin(1.3 * s), 1.0 + 0.8 * std::sin(0.7 * s));
    const Eigen::Vector3d phi(0.2 * std::sin(s), 0.1 * std::cos(0.5 * s), s);
    poses.emplace_back(so3::exp(phi), p);
  }
  return poses;
}

/// Straight line along x, `step_m` apart, identity orientation.
inline std::vector<SE3> straightLine(std::size_t n, double step_m) {
  std::vector<SE3> poses;
  for (std::size_t k = 0; k < n; ++k) {
    poses.emplace_back(Eigen::Matrix3d::Identity(), Eigen::Vector3d(step_m * static_cast<double>(k), 0, 0));
  }
  return poses;
}

}  // namespace ssf::test
