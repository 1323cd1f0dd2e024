#pragma once
// Worlds generated around a real, given motion (rather than motion generated inside a
// world): a room or hall around a EuRoC flight, a street along a KITTI drive. Whatever is
// placed keeps its distance from the path, so no frame is rendered inside an object and
// the recorded motion never passes through one.
//
// Frames: W world, z up. Paths are positions in W [m] sampled densely along the motion.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "ssf/simulator/world.h"

namespace ssf::simulator {

struct RoomAroundPathOptions {
  double wall_margin_m = 2.5;      ///< walls this far outside the path's x-y bounding box [m]
  double floor_margin_m = 0.3;     ///< floor this far below the lowest path point [m] (a landing MAV sits near it)
  double ceiling_margin_m = 1.5;   ///< ceiling this far above the highest point [m]
  double clearance_m = 0.5;        ///< every object keeps this distance from every path point [m]
  int furniture_count = 40;        ///< boxes along the walls (attempts)
  int clutter_count = 60;          ///< boxes and cylinders anywhere on the floor (attempts)
  int poster_count = 24;           ///< thin textured panels on the walls
  int hanging_count = 12;          ///< boxes hanging from the ceiling (attempts)
};

/// A finalized room: floor, ceiling, four walls, posters, furniture, floor clutter,
/// pillars and hanging boxes, every box and cylinder at least options.clearance_m from
/// every point of `path`. Throws std::invalid_argument on an empty path.
World buildRoomAroundPath(const std::vector<Eigen::Vector3d>& path, const RoomAroundPathOptions& options,
                          std::uint64_t seed);

struct StreetAlongRouteOptions {
  double road_half_width_m = 5.5;    ///< driven surface either side of the route [m]
  double parking_width_m = 2.5;      ///< strip beside the road with parked cars [m]
  double sidewalk_width_m = 3.5;     ///< strip with poles and trees [m]
  double building_setback_max_m = 4.0;  ///< extra distance of a building from the sidewalk [m]
  double building_height_min_m = 6.0;   ///< [m]
  double building_height_max_m = 25.0;  ///< [m]
  double gap_probability = 0.15;     ///< chance of a gap instead of the next building
  double parked_car_probability = 0.35;  ///< per 7 m slot of the parking strip
  double pole_spacing_m = 20.0;      ///< mean spacing of poles/trees along each side [m]
  double cell_m = 0.5;               ///< resolution of the occupancy map that keeps objects apart [m]
};

/// A finalized street world along a driven route. `ground` are the road-surface points
/// under the vehicle (W, z up), dense along the route (every metre or so; points closer
/// than 0.5 m to the previous one are skipped). Road segments follow the route's height
/// and slope; parked cars, poles, trees and buildings stand on both sides and are placed
/// only where every part of them is at least road_half_width_m (parked cars, tree crowns),
/// + parking strip (poles) or + sidewalk (buildings) from every route point (exact
/// point-to-footprint distances), so the road stays free where the route crosses or
/// revisits itself.
World buildStreetAlongRoute(const std::vector<Eigen::Vector3d>& ground, const StreetAlongRouteOptions& options,
                            std::uint64_t seed);

/// Distance from p to the nearest point of a box or of a cylinder [m] (0 inside).
double distanceToBox(const Box& box, const Eigen::Vector3d& p);
double distanceToCylinder(const Cylinder& cylinder, const Eigen::Vector3d& p);

}  // namespace ssf::simulator
