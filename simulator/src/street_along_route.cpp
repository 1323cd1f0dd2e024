// A street world along a given drive: road segments that follow the route's height and
// slope, a parking strip and a raised sidewalk on both sides, parked cars, poles, trees
// and buildings. Placement goes through a clearance map (distance of every cell to the
// nearest route point), so nothing but the flat road surface and its markings ever lies
// within road_half_width_m of any part of the route, including where the route crosses
// or revisits itself (KITTI 00, 05, 07 and 09 close loops).
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "ssf/simulator/material_library.h"
#include "ssf/simulator/random.h"
#include "ssf/simulator/real_motion_worlds.h"

namespace ssf::simulator {
namespace {

/// A point of the route with its local horizontal frame.
struct RoutePoint {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();   ///< road surface [m]
  Eigen::Vector2d dir = Eigen::Vector2d::UnitX(); ///< horizontal direction of travel
  Eigen::Vector2d left = Eigen::Vector2d::UnitY();
  double s = 0.0;                                 ///< arc length [m]
};

std::vector<RoutePoint> routePoints(const std::vector<Eigen::Vector3d>& ground, double spacing) {
  std::vector<RoutePoint> out;
  for (const auto& g : ground) {
    if (out.empty() || (g - out.back().p).head<2>().norm() >= spacing) {
      RoutePoint r;
      r.p = g;
      r.s = out.empty() ? 0.0 : out.back().s + (g - out.back().p).head<2>().norm();
      out.push_back(r);
    }
  }
  for (std::size_t k = 0; k < out.size(); ++k) {
    const std::size_t a = k == 0 ? 0 : k - 1, b = std::min(out.size() - 1, k + 1);
    Eigen::Vector2d d = (out[b].p - out[a].p).head<2>();
    if (d.norm() < 1e-9) d = Eigen::Vector2d::UnitX();
    out[k].dir = d.normalized();
    out[k].left = Eigen::Vector2d(-out[k].dir.y(), out[k].dir.x());
  }
  return out;
}

/// Exact clearance of horizontal rectangles from the route (route points bucketed on a
/// coarse grid), and a fine occupancy grid so objects do not overlap each other.
class ClearanceMap {
 public:
  ClearanceMap(const std::vector<RoutePoint>& route, double cell, double margin) : cell_(cell) {
    Eigen::Vector2d lo = route.front().p.head<2>(), hi = lo;
    for (const auto& r : route) {
      lo = lo.cwiseMin(r.p.head<2>());
      hi = hi.cwiseMax(r.p.head<2>());
    }
    origin_ = lo - Eigen::Vector2d::Constant(margin);
    nx_ = static_cast<int>(std::ceil((hi.x() - lo.x() + 2 * margin) / cell)) + 1;
    ny_ = static_cast<int>(std::ceil((hi.y() - lo.y() + 2 * margin) / cell)) + 1;
    occupied_.assign(static_cast<std::size_t>(nx_) * ny_, 0);
    bx_ = static_cast<int>(std::ceil((hi.x() - lo.x() + 2 * margin) / kBucket)) + 1;
    by_ = static_cast<int>(std::ceil((hi.y() - lo.y() + 2 * margin) / kBucket)) + 1;
    buckets_.resize(static_cast<std::size_t>(bx_) * by_);
    for (const auto& r : route) {
      const int i = bucketX(r.p.x()), j = bucketY(r.p.y());
      buckets_[static_cast<std::size_t>(j) * bx_ + i].push_back(r.p.head<2>());
    }
  }

  /// Smallest distance from a route point to the rectangle (centre, unit axis, half
  /// sizes), looking `reach` [m] around it (infinity when no route point is that close).
  double routeDistance(const Eigen::Vector2d& c, const Eigen::Vector2d& axis, double half_along, double half_across,
                       double reach) const {
    const Eigen::Vector2d across(-axis.y(), axis.x());
    const double r = std::hypot(half_along, half_across) + reach;
    double best = std::numeric_limits<double>::infinity();
    for (int j = std::max(0, bucketY(c.y() - r)); j <= std::min(by_ - 1, bucketY(c.y() + r)); ++j) {
      for (int i = std::max(0, bucketX(c.x() - r)); i <= std::min(bx_ - 1, bucketX(c.x() + r)); ++i) {
        for (const Eigen::Vector2d& p : buckets_[static_cast<std::size_t>(j) * bx_ + i]) {
          const Eigen::Vector2d d = p - c;
          const double da = std::max(0.0, std::abs(d.dot(axis)) - half_along);
          const double dc = std::max(0.0, std::abs(d.dot(across)) - half_across);
          best = std::min(best, std::hypot(da, dc));
        }
      }
    }
    return best;
  }

  /// Whether any cell whose centre lies in the rectangle is taken; `mark` takes them.
  bool taken(const Eigen::Vector2d& c, const Eigen::Vector2d& axis, double half_along, double half_across,
             bool mark) {
    const Eigen::Vector2d across(-axis.y(), axis.x());
    const double reach = std::hypot(half_along, half_across) + cell_;
    bool any = false;
    for (int j = std::max(0, cellY(c.y() - reach)); j <= std::min(ny_ - 1, cellY(c.y() + reach)); ++j) {
      for (int i = std::max(0, cellX(c.x() - reach)); i <= std::min(nx_ - 1, cellX(c.x() + reach)); ++i) {
        const Eigen::Vector2d d = origin_ + cell_ * Eigen::Vector2d(i + 0.5, j + 0.5) - c;
        if (std::abs(d.dot(axis)) > half_along || std::abs(d.dot(across)) > half_across) continue;
        unsigned char& cell = occupied_[static_cast<std::size_t>(j) * nx_ + i];
        if (cell) any = true;
        if (mark) cell = 1;
      }
    }
    return any;
  }

 private:
  static constexpr double kBucket = 8.0;  ///< route-point bucket size [m]
  int cellX(double x) const { return static_cast<int>(std::floor((x - origin_.x()) / cell_)); }
  int cellY(double y) const { return static_cast<int>(std::floor((y - origin_.y()) / cell_)); }
  int bucketX(double x) const { return static_cast<int>(std::floor((x - origin_.x()) / kBucket)); }
  int bucketY(double y) const { return static_cast<int>(std::floor((y - origin_.y()) / kBucket)); }

  double cell_;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  int nx_ = 0, ny_ = 0, bx_ = 0, by_ = 0;
  std::vector<unsigned char> occupied_;
  std::vector<std::vector<Eigen::Vector2d>> buckets_;
};

/// A box lying on the road between two route points, top face on the line a-b.
Box slabBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double lateral, double half_width,
                double thickness, double top_above, double overlap, int material) {
  Eigen::Vector3d x = b - a;
  const double len = x.norm();
  x /= len;
  Eigen::Vector3d z = Eigen::Vector3d::UnitZ() - x.z() * x;
  z.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Box box;
  box.R_W_box.col(0) = x;
  box.R_W_box.col(1) = y;
  box.R_W_box.col(2) = z;
  box.half_extents = Eigen::Vector3d(0.5 * len + overlap, half_width, 0.5 * thickness);
  box.center = 0.5 * (a + b) + lateral * y + (top_above - 0.5 * thickness) * z;
  box.side_material = box.top_material = material;
  return box;
}

Eigen::Matrix3d yawMatrix(const Eigen::Vector2d& dir) {
  return Eigen::AngleAxisd(std::atan2(dir.y(), dir.x()), Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

}  // namespace

World buildStreetAlongRoute(const std::vector<Eigen::Vector3d>& ground, const StreetAlongRouteOptions& o,
                            std::uint64_t seed) {
  if (ground.size() < 2) throw std::invalid_argument("buildStreetAlongRoute: need at least 2 route points");
  Random rng(mix64(seed ^ 0x57EE7ULL));
  const std::vector<RoutePoint> route = routePoints(ground, 0.5);
  if (route.size() < 2) throw std::invalid_argument("buildStreetAlongRoute: route shorter than 0.5 m");
  const double hw = o.road_half_width_m;
  const double parking_edge = hw + o.parking_width_m;
  const double sidewalk_edge = parking_edge + o.sidewalk_width_m;
  ClearanceMap map(route, o.cell_m, sidewalk_edge + o.building_setback_max_m + 40.0);

  World world;
  double z_min = route.front().p.z();
  for (const auto& r : route) z_min = std::min(z_min, r.p.z());
  world.addPlane({Eigen::Vector3d::UnitZ(), z_min - 0.3, world.addMaterial(randomPavement(rng))});
  const int asphalt = world.addMaterial(randomPavement(rng));
  Material paving = randomFloor(rng);
  paving.kind = TextureKind::kTiles;
  paving.scale = rng.uniform(0.4, 0.7);
  const int sidewalk_material = world.addMaterial(paving);
  Material paint;
  paint.kind = TextureKind::kNoise;
  paint.base = 0.92;
  paint.contrast = 0.15;
  paint.detail = 0.05;
  paint.seed = rng.next();
  const int paint_material = world.addMaterial(paint);
  Material metal;
  metal.kind = TextureKind::kNoise;
  metal.base = 0.3;
  metal.contrast = 0.4;
  metal.scale = 0.5;
  metal.seed = rng.next();
  const int pole_material = world.addMaterial(metal);
  std::vector<int> roofs, facades, cars;
  for (int k = 0; k < 4; ++k) roofs.push_back(world.addMaterial(randomPavement(rng)));
  for (int k = 0; k < 12; ++k) facades.push_back(world.addMaterial(randomFacade(rng)));
  for (int k = 0; k < 8; ++k) cars.push_back(world.addMaterial(randomClutter(rng)));
  const int foliage = world.addMaterial(randomFoliage(rng));
  Material bark = randomPavement(rng);
  bark.tint = Eigen::Vector3d(0.8, 0.6, 0.45);
  const int bark_material = world.addMaterial(bark);
  auto pick = [&](const std::vector<int>& list) {
    return list[static_cast<std::size_t>(rng.uniformInt(0, static_cast<int>(list.size()) - 1))];
  };

  // Road, markings and sidewalks: slabs between route points about 4 m apart.
  std::vector<std::size_t> knots{0};
  for (std::size_t k = 1; k < route.size(); ++k) {
    if (route[k].s - route[knots.back()].s >= 4.0 || k + 1 == route.size()) knots.push_back(k);
  }
  for (std::size_t n = 0; n + 1 < knots.size(); ++n) {
    const Eigen::Vector3d& a = route[knots[n]].p;
    const Eigen::Vector3d& b = route[knots[n + 1]].p;
    if ((b - a).norm() < 0.3) continue;
    world.addBox(slabBetween(a, b, 0.0, parking_edge, 0.3, 0.0, 0.4, asphalt));
    if (n % 2 == 0) {  // dashed lane lines, 4 m on, 4 m off
      for (double lateral : {-2.0, 2.0}) world.addBox(slabBetween(a, b, lateral, 0.08, 0.04, 0.01, -0.5, paint_material));
    }
    for (int side : {1, -1}) {
      const Box walk = slabBetween(a, b, side * (parking_edge + 0.5 * o.sidewalk_width_m), 0.5 * o.sidewalk_width_m,
                                   0.45, 0.15, 0.3, sidewalk_material);
      const double d = map.routeDistance(walk.center.head<2>(), walk.R_W_box.col(0).head<2>().normalized(),
                                         walk.half_extents.x(), walk.half_extents.y(), parking_edge);
      if (d >= parking_edge - 0.3) world.addBox(walk);
    }
  }

  for (int side : {1, -1}) {
    // Buildings.
    double next_s = rng.uniform(0.0, 10.0);
    for (const RoutePoint& r : route) {
      if (r.s < next_s) continue;
      if (rng.bernoulli(o.gap_probability)) {
        next_s = r.s + rng.uniform(8.0, 20.0);
        continue;
      }
      const double width = rng.uniform(8.0, 25.0), depth = rng.uniform(8.0, 16.0);
      const double height = rng.uniform(o.building_height_min_m, o.building_height_max_m);
      const double setback = rng.bernoulli(0.5) ? 0.2 : rng.uniform(0.2, o.building_setback_max_m);
      const Eigen::Vector2d c = r.p.head<2>() + side * (sidewalk_edge + setback + 0.5 * depth) * r.left +
                                0.5 * width * r.dir;
      if (map.routeDistance(c, r.dir, 0.5 * width, 0.5 * depth, sidewalk_edge) < sidewalk_edge ||
          map.taken(c, r.dir, 0.5 * width, 0.5 * depth, false)) {
        next_s = r.s + 2.0;
        continue;
      }
      map.taken(c, r.dir, 0.5 * width, 0.5 * depth, true);
      Box b;
      const double base = r.p.z() - 4.0;  // sunk into the ground, so slopes never show its bottom
      b.center << c, 0.5 * (base + r.p.z() + height);
      b.R_W_box = yawMatrix(r.dir);
      b.half_extents = Eigen::Vector3d(0.5 * width, 0.5 * depth, 0.5 * (r.p.z() + height - base));
      b.side_material = pick(facades);
      b.top_material = pick(roofs);
      world.addBox(b);
      next_s = r.s + width + (rng.bernoulli(0.3) ? rng.uniform(0.5, 3.0) : 0.0);
    }
    // Parked cars in the parking strip.
    next_s = rng.uniform(0.0, 7.0);
    for (const RoutePoint& r : route) {
      if (r.s < next_s) continue;
      next_s = r.s + 7.0;
      if (!rng.bernoulli(o.parked_car_probability)) continue;
      const Eigen::Vector3d size(rng.uniform(3.8, 4.8), rng.uniform(1.7, 1.9), rng.uniform(1.3, 1.8));
      const Eigen::Vector2d c = r.p.head<2>() + side * (hw + 0.5 * o.parking_width_m) * r.left;
      if (map.routeDistance(c, r.dir, 0.5 * size.x(), 0.5 * size.y(), hw + 0.1) < hw + 0.1 ||
          map.taken(c, r.dir, 0.5 * size.x(), 0.5 * size.y(), false)) {
        continue;
      }
      map.taken(c, r.dir, 0.5 * size.x(), 0.5 * size.y(), true);
      Box b;
      b.center << c, r.p.z() + 0.05 + 0.5 * size.z();
      b.R_W_box = yawMatrix(r.dir);
      b.half_extents = 0.5 * size;
      b.side_material = b.top_material = pick(cars);
      world.addBox(b);
    }
    // Poles and trees on the sidewalk, crowns never reaching over the driven road.
    next_s = rng.uniform(0.0, o.pole_spacing_m);
    for (const RoutePoint& r : route) {
      if (r.s < next_s) continue;
      next_s = r.s + rng.uniform(0.5, 1.5) * o.pole_spacing_m;
      const Eigen::Vector2d c = r.p.head<2>() + side * (parking_edge + 0.6) * r.left;
      const bool tree = rng.bernoulli(0.4);
      const double reach = tree ? std::min(1.5, parking_edge + 0.6 - hw - 0.2) : 0.15;
      const double needed = tree ? hw + 0.1 : parking_edge - 0.2;
      if (map.routeDistance(c, r.dir, reach, reach, needed) < needed || map.taken(c, r.dir, reach, reach, false)) {
        continue;
      }
      map.taken(c, r.dir, 0.3, 0.3, true);
      const double z0 = r.p.z() + 0.15;
      if (!tree) {
        world.addCylinder({c, rng.uniform(0.08, 0.15), z0 - 1.0, z0 + rng.uniform(4.0, 8.0), pole_material});
      } else {
        world.addCylinder({c, rng.uniform(0.15, 0.25), z0 - 1.0, z0 + 3.0, bark_material});
        world.addCylinder({c, rng.uniform(0.8, reach), z0 + rng.uniform(2.6, 3.0), z0 + rng.uniform(5.0, 7.0), foliage});
      }
    }
  }
  world.finalize();
  return world;
}

}  // namespace ssf::simulator
