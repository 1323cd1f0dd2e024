// A room or hall built around a given flight: the walls stand outside the path's x-y
// bounding box, the floor under its lowest point, the ceiling over its highest; posters,
// furniture, floor clutter, pillars and hanging boxes fill the volume wherever they keep
// their clearance from every path point (EuRoC's Vicon rooms have ladders, mats, boxes and
// a cluttered floor; a bare box room would leave the camera staring at blank walls).
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ssf/simulator/material_library.h"
#include "ssf/simulator/random.h"
#include "ssf/simulator/real_motion_worlds.h"

namespace ssf::simulator {
namespace {

/// Path points thinned to about 5 cm apart (clearance checks stay cheap for long flights).
std::vector<Eigen::Vector3d> thin(const std::vector<Eigen::Vector3d>& path, double spacing) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& p : path) {
    if (out.empty() || (p - out.back()).norm() >= spacing) out.push_back(p);
  }
  if (!path.empty() && (path.back() - out.back()).norm() > 0.0) out.push_back(path.back());
  return out;
}

template <typename Shape, typename Distance>
bool clearOf(const Shape& shape, const std::vector<Eigen::Vector3d>& points, double clearance, Distance distance) {
  for (const auto& p : points) {
    if (distance(shape, p) < clearance) return false;
  }
  return true;
}

}  // namespace

double distanceToBox(const Box& box, const Eigen::Vector3d& p) {
  const Eigen::Vector3d local = box.R_W_box.transpose() * (p - box.center);
  const Eigen::Vector3d outside = (local.cwiseAbs() - box.half_extents).cwiseMax(0.0);
  return outside.norm();
}

double distanceToCylinder(const Cylinder& c, const Eigen::Vector3d& p) {
  const double radial = std::max(0.0, (p.head<2>() - c.center_xy).norm() - c.radius);
  const double vertical = std::max({0.0, c.z_min - p.z(), p.z() - c.z_max});
  return std::hypot(radial, vertical);
}

World buildRoomAroundPath(const std::vector<Eigen::Vector3d>& path, const RoomAroundPathOptions& o,
                          std::uint64_t seed) {
  if (path.empty()) throw std::invalid_argument("buildRoomAroundPath: empty path");
  Random rng(mix64(seed ^ 0x5007ULL));
  Eigen::Vector3d lo = path.front(), hi = path.front();
  for (const auto& p : path) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const std::vector<Eigen::Vector3d> points = thin(path, 0.05);
  const double x0 = lo.x() - o.wall_margin_m, x1 = hi.x() + o.wall_margin_m;
  const double y0 = lo.y() - o.wall_margin_m, y1 = hi.y() + o.wall_margin_m;
  const double z0 = lo.z() - o.floor_margin_m, z1 = hi.z() + o.ceiling_margin_m;
  const double L = x1 - x0, W = y1 - y0, H = z1 - z0;

  World world;
  world.addPlane({Eigen::Vector3d::UnitZ(), z0, world.addMaterial(randomFloor(rng))});
  Material ceiling = randomFloor(rng);
  ceiling.kind = TextureKind::kTiles;
  ceiling.scale = rng.uniform(0.6, 1.2);
  ceiling.base = 0.7;
  world.addPlane({-Eigen::Vector3d::UnitZ(), -z1, world.addMaterial(ceiling)});
  constexpr double kThick = 0.3;
  const Eigen::Vector3d centres[4] = {{x0 - 0.5 * kThick, 0.5 * (y0 + y1), 0.5 * (z0 + z1)},
                                      {x1 + 0.5 * kThick, 0.5 * (y0 + y1), 0.5 * (z0 + z1)},
                                      {0.5 * (x0 + x1), y0 - 0.5 * kThick, 0.5 * (z0 + z1)},
                                      {0.5 * (x0 + x1), y1 + 0.5 * kThick, 0.5 * (z0 + z1)}};
  const Eigen::Vector3d halves[4] = {{0.5 * kThick, 0.5 * W + kThick, 0.5 * H},
                                     {0.5 * kThick, 0.5 * W + kThick, 0.5 * H},
                                     {0.5 * L + kThick, 0.5 * kThick, 0.5 * H},
                                     {0.5 * L + kThick, 0.5 * kThick, 0.5 * H}};
  for (int k = 0; k < 4; ++k) {
    Box wall;
    wall.center = centres[k];
    wall.half_extents = halves[k];
    wall.side_material = wall.top_material = world.addMaterial(randomWall(rng));
    world.addBox(wall);
  }
  auto wallPoint = [&](int k, double along, Eigen::Vector2d* p, Eigen::Vector2d* inward) {
    switch (k) {
      case 0: *p = {x0, y0 + along * W}; *inward = {1, 0}; break;
      case 1: *p = {x1, y0 + along * W}; *inward = {-1, 0}; break;
      case 2: *p = {x0 + along * L, y0}; *inward = {0, 1}; break;
      default: *p = {x0 + along * L, y1}; *inward = {0, -1}; break;
    }
  };
  auto yawed = [](double yaw) { return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix(); };
  auto addIfClear = [&](const Box& b) {
    if (clearOf(b, points, o.clearance_m, distanceToBox)) world.addBox(b);
  };

  for (int n = 0; n < o.poster_count; ++n) {
    Eigen::Vector2d p, inward;
    wallPoint(rng.uniformInt(0, 3), rng.uniform(0.05, 0.95), &p, &inward);
    Box poster;
    const double w = rng.uniform(0.5, 1.8), h = rng.uniform(0.5, 1.4);
    poster.center << p + 0.02 * inward, z0 + rng.uniform(0.8, std::max(0.9, H - 0.8));
    poster.R_W_box = yawed(std::atan2(inward.y(), inward.x()));
    poster.half_extents = Eigen::Vector3d(0.02, 0.5 * w, 0.5 * h);
    poster.side_material = poster.top_material = world.addMaterial(randomClutter(rng));
    addIfClear(poster);
  }
  std::vector<int> clutter_materials;
  for (int k = 0; k < 12; ++k) clutter_materials.push_back(world.addMaterial(randomClutter(rng)));
  auto clutterMaterial = [&] { return clutter_materials[static_cast<std::size_t>(rng.uniformInt(0, 11))]; };
  for (int n = 0; n < o.furniture_count; ++n) {  // shelves, cabinets, stacked crates
    Eigen::Vector2d p, inward;
    wallPoint(rng.uniformInt(0, 3), rng.uniform(0.03, 0.97), &p, &inward);
    const double depth = rng.uniform(0.4, 1.5), width = rng.uniform(0.6, 2.5), height = rng.uniform(0.4, 2.5);
    Box b;
    b.center << p + (0.5 * depth + 0.05) * inward, z0 + 0.5 * height;
    b.R_W_box = yawed(std::atan2(inward.y(), inward.x()) + rng.uniform(-0.15, 0.15));
    b.half_extents = Eigen::Vector3d(0.5 * depth, 0.5 * width, 0.5 * height);
    b.side_material = clutterMaterial();
    b.top_material = clutterMaterial();
    addIfClear(b);
  }
  for (int n = 0; n < o.clutter_count; ++n) {  // mats, boxes, pillars anywhere on the floor
    const Eigen::Vector2d c(rng.uniform(x0 + 0.3, x1 - 0.3), rng.uniform(y0 + 0.3, y1 - 0.3));
    const double pick = rng.uniform();
    if (pick < 0.7) {
      const double s = rng.uniform(0.2, 1.0);
      Box b;
      b.center << c, z0 + 0.5 * s;
      b.R_W_box = yawed(rng.uniform(0.0, 3.14));
      b.half_extents = 0.5 * Eigen::Vector3d(s * rng.uniform(0.7, 1.8), s * rng.uniform(0.7, 1.8), s);
      b.side_material = clutterMaterial();
      b.top_material = clutterMaterial();
      addIfClear(b);
    } else {
      const Cylinder cyl{c, rng.uniform(0.1, 0.35), z0, pick < 0.85 ? z0 + rng.uniform(0.3, 1.2) : z1,
                         clutterMaterial()};
      if (clearOf(cyl, points, o.clearance_m, distanceToCylinder)) world.addCylinder(cyl);
    }
  }
  for (int n = 0; n < o.hanging_count; ++n) {  // lamps, ducts, banners from the ceiling
    const Eigen::Vector2d c(rng.uniform(x0 + 0.3, x1 - 0.3), rng.uniform(y0 + 0.3, y1 - 0.3));
    const double drop = rng.uniform(0.2, 0.8);
    Box b;
    b.center << c, z1 - 0.5 * drop;
    b.R_W_box = yawed(rng.uniform(0.0, 3.14));
    b.half_extents = 0.5 * Eigen::Vector3d(rng.uniform(0.3, 2.0), rng.uniform(0.2, 0.8), drop);
    b.side_material = clutterMaterial();
    b.top_material = clutterMaterial();
    addIfClear(b);
  }
  world.finalize();
  return world;
}

}  // namespace ssf::simulator
