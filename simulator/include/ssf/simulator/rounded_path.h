#pragma once
// A planar polyline whose corners are replaced by circular arcs tangent to both legs,
// parameterized by arc length s [m]: position, heading and curvature are continuous in
// position and heading (curvature jumps at arc ends; the spline fit smooths it).
#include <vector>

#include <Eigen/Core>

namespace ssf::simulator {

class RoundedPath {
 public:
  /// `waypoints` (>= 2, consecutive ones distinct); every corner is rounded with
  /// `corner_radius` [m], shrunk where a leg is too short for it.
  RoundedPath(std::vector<Eigen::Vector2d> waypoints, double corner_radius);

  double length() const { return length_; }
  /// s is clamped to [0, length()]; beyond the ends the path continues straight.
  Eigen::Vector2d position(double s) const;
  double heading(double s) const;     ///< [rad], counter-clockwise from +x
  double curvature(double s) const;   ///< [1/m], positive turning left
  /// Arc-length intervals [start, end] of the rounded corners.
  std::vector<std::pair<double, double>> arcs() const;
  const std::vector<Eigen::Vector2d>& waypoints() const { return waypoints_; }

 private:
  struct Piece {
    double s0 = 0.0, length = 0.0;
    Eigen::Vector2d start = Eigen::Vector2d::Zero();
    double heading0 = 0.0;
    double curvature = 0.0;  ///< 0 for a straight piece
  };
  const Piece& pieceAt(double s) const;

  std::vector<Eigen::Vector2d> waypoints_;
  std::vector<Piece> pieces_;
  double length_ = 0.0;
};

}  // namespace ssf::simulator
