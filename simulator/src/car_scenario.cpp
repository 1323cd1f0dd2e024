// Car profile: a street canyon along a staircase route (east, then north or south, then
// east again, ...) so streets never cross each other; buildings, sidewalks, lane dashes,
// parked cars, poles and trees line it. The car keeps to the centre line, cruising
// 5-15 m/s per street, slowing for the turns and sometimes stopping.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ssf/simulator/material_library.h"
#include "ssf/simulator/rounded_path.h"
#include "ssf/simulator/scenario.h"
#include "ssf/simulator/spline_trajectory.h"
#include "street_builder.h"

namespace ssf::simulator {
namespace {

constexpr double kPlanDt = 0.01;  // speed planning step [s]

/// Speed along the path over time, at kPlanDt steps.
struct SpeedPlan {
  std::vector<double> s, v, a_long, a_lat;  ///< a_* low-pass filtered (for attitude)
  double v0 = 0.0;

  /// Linear interpolation; before the start the car drives straight back at v0.
  void at(double t, double* s_out, double* a_long_out, double* a_lat_out) const {
    if (t <= 0.0) {
      *s_out = v0 * t;
      *a_long_out = a_long.front();
      *a_lat_out = a_lat.front();
      return;
    }
    const double x = t / kPlanDt;
    const auto i = static_cast<std::size_t>(x);
    if (i + 1 >= s.size()) {
      *s_out = s.back() + v.back() * (t - kPlanDt * static_cast<double>(s.size() - 1));
      *a_long_out = a_long.back();
      *a_lat_out = a_lat.back();
      return;
    }
    const double f = x - static_cast<double>(i);
    *s_out = s[i] + f * (s[i + 1] - s[i]);
    *a_long_out = a_long[i] + f * (a_long[i + 1] - a_long[i]);
    *a_lat_out = a_lat[i] + f * (a_lat[i + 1] - a_lat[i]);
  }
};

SpeedPlan planSpeed(const RoundedPath& path, const CarOptions& o, double duration_s, Random& rng) {
  struct Constraint {
    double s, v, wait;
  };
  const double turn_speed = std::min(o.speed_max_mps, std::sqrt(o.lateral_accel_max_mps2 * o.turn_radius_m));
  std::vector<Constraint> constraints;
  // Straight intervals between the arcs, each with its own cruise speed and maybe a stop.
  std::vector<std::pair<double, double>> straights;
  double cursor = 0.0;
  for (const auto& arc : path.arcs()) {
    straights.emplace_back(cursor, arc.first);
    constraints.push_back({arc.first, turn_speed, 0.0});
    cursor = arc.second;
  }
  straights.emplace_back(cursor, path.length() + 1e6);
  std::vector<double> cruise;
  for (const auto& st : straights) {
    cruise.push_back(rng.uniform(o.speed_min_mps, o.speed_max_mps));
    const double len = std::min(st.second, path.length()) - st.first;
    if (len > 60.0 && rng.bernoulli(o.stop_probability)) {
      constraints.push_back({st.first + rng.uniform(0.35, 0.75) * len, 0.0,
                             rng.uniform(o.stop_duration_min_s, o.stop_duration_max_s)});
    }
  }
  std::sort(constraints.begin(), constraints.end(), [](const Constraint& a, const Constraint& b) { return a.s < b.s; });
  auto speedLimit = [&](double s) {
    for (std::size_t k = 0; k < straights.size(); ++k) {
      if (s < straights[k].second) return s >= straights[k].first ? cruise[k] : turn_speed;
    }
    return cruise.back();
  };

  SpeedPlan plan;
  plan.v0 = cruise.front();
  double s = 0.0, v = plan.v0, wait = 0.0, a_f = 0.0, lat_f = 0.0;
  std::size_t next = 0;  // first constraint not yet passed
  const auto steps = static_cast<std::size_t>((duration_s + 2.0) / kPlanDt) + 2;
  constexpr double kTau = 0.35;  // attitude lag behind the acceleration [s]
  for (std::size_t k = 0; k < steps; ++k) {
    const double v_before = v;
    if (wait > 0.0) {
      wait -= kPlanDt;
      v = 0.0;
    } else {
      while (next < constraints.size() && constraints[next].s < s - 1e-9) ++next;
      double allowed = speedLimit(s);
      for (std::size_t c = next; c < constraints.size() && constraints[c].s < s + 200.0; ++c) {
        allowed = std::min(allowed, std::sqrt(constraints[c].v * constraints[c].v +
                                              2.0 * o.decel_max_mps2 * std::max(0.0, constraints[c].s - s)));
      }
      if (next < constraints.size() && constraints[next].v == 0.0 && constraints[next].s - s < 0.02) {
        s = constraints[next].s;  // arrived at a stop
        v = 0.0;
        wait = constraints[next].wait;
        ++next;
      } else if (v < allowed) {
        v = std::min(allowed, v + o.accel_max_mps2 * kPlanDt);
      } else {
        v = std::max(allowed, v - 1.5 * o.decel_max_mps2 * kPlanDt);
      }
    }
    const double accel = (v - v_before) / kPlanDt;
    a_f += (accel - a_f) * kPlanDt / kTau;
    lat_f += (v * v * path.curvature(s) - lat_f) * kPlanDt / kTau;
    plan.s.push_back(s);
    plan.v.push_back(v);
    plan.a_long.push_back(a_f);
    plan.a_lat.push_back(lat_f);
    s += v * kPlanDt;
  }
  return plan;
}

void buildStreets(World* world, const std::vector<Eigen::Vector2d>& route, const CarOptions& o, Random& rng) {
  const double hw = o.street_half_width_m;
  constexpr double kSidewalk = 3.0;
  Material asphalt = randomPavement(rng);
  world->addPlane({Eigen::Vector3d::UnitZ(), 0.0, world->addMaterial(asphalt)});
  Material paving = randomFloor(rng);
  paving.kind = TextureKind::kTiles;
  paving.scale = rng.uniform(0.4, 0.7);
  const int sidewalk_material = world->addMaterial(paving);
  Material paint;
  paint.kind = TextureKind::kNoise;
  paint.base = 0.92;
  paint.contrast = 0.15;
  paint.detail = 0.05;
  paint.seed = rng.next();
  const int paint_material = world->addMaterial(paint);
  Material metal;
  metal.kind = TextureKind::kNoise;
  metal.base = 0.3;
  metal.contrast = 0.4;
  metal.scale = 0.5;
  metal.seed = rng.next();
  const int pole_material = world->addMaterial(metal);
  std::vector<int> roof_materials;
  for (int k = 0; k < 4; ++k) roof_materials.push_back(world->addMaterial(randomPavement(rng)));
  std::vector<int> facade_materials;
  for (int k = 0; k < 12; ++k) facade_materials.push_back(world->addMaterial(randomFacade(rng)));
  std::vector<int> car_materials;
  for (int k = 0; k < 8; ++k) car_materials.push_back(world->addMaterial(randomClutter(rng)));
  const int foliage = world->addMaterial(randomFoliage(rng));
  Material bark = randomPavement(rng);
  bark.tint = Eigen::Vector3d(0.8, 0.6, 0.45);
  const int bark_material = world->addMaterial(bark);

  // Deep enough to look like blocks, shallow enough never to reach the next parallel street.
  const double max_depth = std::clamp(0.5 * o.block_length_min_m - hw - 3.0, 4.0, 20.0);
  for (int side : {1, -1}) {
    const auto lines = frontageLines(route, hw, side);
    for (std::size_t leg = 0; leg < lines.size(); ++leg) {
      const FrontageLine& line = lines[leg];
      const double len = line.length();
      // Sidewalk along the whole frontage, on the street side.
      world->addBox(boxOnLine(line, 0.5 * len, -0.5 * kSidewalk, {len, kSidewalk, 0.15}, 0.0, sidewalk_material,
                              sidewalk_material));
      // Buildings, with occasional gaps (side streets, courtyards).
      double x = 0.0;
      while (x < len - 4.0) {
        if (rng.bernoulli(0.12)) {
          x += rng.uniform(8.0, 14.0);
          continue;
        }
        const double width = std::min(rng.uniform(8.0, 30.0), len - x);
        const double depth = rng.uniform(0.5, 1.0) * max_depth;
        const double height = rng.uniform(o.building_height_min_m, o.building_height_max_m);
        const double setback = rng.bernoulli(0.5) ? 0.0 : rng.uniform(0.0, 1.5);
        const int facade = facade_materials[static_cast<std::size_t>(rng.uniformInt(0, 11))];
        const int roof = roof_materials[static_cast<std::size_t>(rng.uniformInt(0, 3))];
        world->addBox(boxOnLine(line, x + 0.5 * width, setback + 0.5 * depth, {width, depth, height}, 0.0, facade,
                                roof));
        x += width + (rng.bernoulli(0.3) ? rng.uniform(0.5, 3.0) : 0.0);
      }
      // Street furniture, kept away from the corners where the car cuts the turn.
      const double margin = o.turn_radius_m + hw + 4.0;
      const double lo = leg == 0 ? 0.0 : margin;
      const double hi = len - (leg + 1 == lines.size() ? 0.0 : margin);
      for (double p = lo + rng.uniform(0.0, 6.0); p < hi - 5.0; p += rng.uniform(6.0, 9.0)) {
        if (!rng.bernoulli(0.35)) continue;
        const Eigen::Vector3d size(rng.uniform(3.8, 4.8), rng.uniform(1.7, 1.9), rng.uniform(1.3, 1.8));
        const int m = car_materials[static_cast<std::size_t>(rng.uniformInt(0, 7))];
        world->addBox(boxOnLine(line, p, -kSidewalk - 1.2, size, 0.05, m, m));
      }
      for (double p = lo + rng.uniform(0.0, 10.0); p < hi; p += rng.uniform(15.0, 30.0)) {
        const Eigen::Vector2d c = line.start + p * line.dir - (kSidewalk - 0.5) * line.away;
        if (rng.bernoulli(0.6)) {
          world->addCylinder({c, rng.uniform(0.08, 0.15), 0.0, rng.uniform(4.0, 8.0), pole_material});
        } else {  // a tree: trunk and crown
          world->addCylinder({c, rng.uniform(0.15, 0.25), 0.0, 3.0, bark_material});
          world->addCylinder({c, rng.uniform(1.0, 1.6), rng.uniform(2.6, 3.0), rng.uniform(5.0, 7.0), foliage});
        }
      }
    }
  }
  // Lane dashes either side of the centre line (the car drives on the centre line).
  const auto centre = frontageLines(route, 0.0, 1);
  for (std::size_t leg = 0; leg < centre.size(); ++leg) {
    const FrontageLine& line = centre[leg];
    const double margin = o.turn_radius_m + hw;
    const double lo = leg == 0 ? 0.0 : margin;
    const double hi = line.length() - (leg + 1 == centre.size() ? 0.0 : margin);
    for (double p = lo; p + 3.0 < hi; p += 9.0) {
      for (double lateral : {-3.2, 3.2}) {
        world->addBox(boxOnLine(line, p + 1.5, lateral, {3.0, 0.15, 0.02}, 0.0, paint_material, paint_material));
      }
    }
  }
}

}  // namespace

Scenario generateCarScenario(const CarOptions& o, double duration_s, std::uint64_t seed) {
  if (o.speed_min_mps > o.speed_max_mps) throw std::invalid_argument("car: speed_min_mps > speed_max_mps");
  Random rng(mix64(seed ^ 0xCA5ULL));
  const auto route =
      staircaseRoute(rng, o.speed_max_mps * (duration_s + 4.0) + 80.0, o.block_length_min_m, o.block_length_max_m,
                     o.block_length_min_m);
  const RoundedPath path(route, o.turn_radius_m);
  const SpeedPlan plan = planSpeed(path, o, duration_s, rng);
  const std::uint64_t rough_seed = rng.next();

  Scenario scenario;
  buildStreets(&scenario.world, route, o, rng);
  scenario.world.finalize();

  auto pose = [&](double t) {
    double s, a_long, a_lat;
    plan.at(t, &s, &a_long, &a_lat);
    const Eigen::Vector2d xy = path.position(s);
    // Road roughness: slow noise along the distance driven.
    const double bump = fractalNoise(rough_seed, s / 4.0, 0.5, 1.0, 2, 1e-6) - 0.5;
    const double rough_p = fractalNoise(rough_seed + 1, s / 3.0, 0.5, 1.0, 2, 1e-6) - 0.5;
    const double rough_r = fractalNoise(rough_seed + 2, s / 3.0, 0.5, 1.0, 2, 1e-6) - 0.5;
    const double yaw = path.heading(s);
    const double pitch = -o.pitch_per_accel * a_long + 2.0 * o.road_roughness_rad * rough_p;
    const double roll = o.roll_per_lateral_accel * a_lat + 2.0 * o.road_roughness_rad * rough_r;
    const Eigen::Quaterniond q = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
    return SE3(q, Eigen::Vector3d(xy.x(), xy.y(), o.imu_height_m + 0.02 * bump));
  };
  scenario.trajectory =
      std::make_unique<SplineTrajectory>(SplineTrajectory::fitFromSamples(pose, 0.0, duration_s, o.knot_spacing_s));
  return scenario;
}

}  // namespace ssf::simulator
