#pragma once
// Geometry shared by the car and hand-held worlds: frontage lines offset from a route
// polyline (mitred at the corners, so structures on the inside of a turn stop where the
// next street begins) and boxes placed along them.
#include <vector>

#include <Eigen/Core>

#include "ssf/simulator/random.h"
#include "ssf/simulator/world.h"

namespace ssf::simulator {

/// A route of legs east, then north or south, then east again, ... (never crossing
/// itself), starting at the origin heading +x, at least `min_length` [m] long. East legs
/// are [leg_min, leg_max] long, north/south legs at least `cross_leg_min`.
std::vector<Eigen::Vector2d> staircaseRoute(Random& rng, double min_length, double leg_min, double leg_max,
                                            double cross_leg_min);

/// One straight leg of a route and its offset lines on both sides.
struct FrontageLine {
  Eigen::Vector2d start = Eigen::Vector2d::Zero();  ///< on the offset line [m]
  Eigen::Vector2d end = Eigen::Vector2d::Zero();    ///< [m]
  Eigen::Vector2d dir = Eigen::Vector2d::UnitX();   ///< along the leg
  Eigen::Vector2d away = Eigen::Vector2d::UnitY();  ///< unit, pointing away from the route
  double length() const { return (end - start).norm(); }
};

/// Left (side = +1) or right (side = -1) offset of every leg of `waypoints` at distance
/// `offset` [m], mitred at interior waypoints.
std::vector<FrontageLine> frontageLines(const std::vector<Eigen::Vector2d>& waypoints, double offset, int side);

/// A yaw-only box: centre of its footprint at `along` [m] from line.start along line.dir
/// and `out` [m] from the line along line.away; sizes along dir, away and z; bottom at z0.
Box boxOnLine(const FrontageLine& line, double along, double out, const Eigen::Vector3d& size, double z0,
              int side_material, int top_material);

}  // namespace ssf::simulator
