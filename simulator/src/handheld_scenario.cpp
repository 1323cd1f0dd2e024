// Hand-held profile: a walk along a staircase route whose legs are either indoor
// corridors (walls with doors and posters, tiled floor, ceiling) or open campus
// (buildings set back from the path, trees, lamp posts, benches). The walker keeps
// 1-1.5 m/s per leg; the camera bobs with each step and sways with each stride, and the
// holder slowly looks around.
#include <algorithm>
#include <cmath>

#include "ssf/simulator/material_library.h"
#include "ssf/simulator/rounded_path.h"
#include "ssf/simulator/scenario.h"
#include "ssf/simulator/spline_trajectory.h"
#include "street_builder.h"

namespace ssf::simulator {
namespace {

constexpr double kPlanDt = 0.01;
constexpr double kCampusOffset = 7.0;     // path to building frontage on campus legs [m]
constexpr double kCampusDepthMax = 6.0;   // building depth on campus legs [m]
constexpr double kWallHeight = 3.0;       // corridor walls and ceiling [m]

void buildWalk(World* world, const std::vector<Eigen::Vector2d>& route, const std::vector<bool>& corridor,
               const HandheldOptions& o, Random& rng) {
  world->addPlane({Eigen::Vector3d::UnitZ(), 0.0, world->addMaterial(randomPavement(rng))});
  const double half = 0.5 * o.corridor_width_m;
  const int floor_material = world->addMaterial(randomFloor(rng));
  Material ceiling = randomFloor(rng);
  ceiling.kind = TextureKind::kTiles;
  ceiling.base = 0.75;
  const int ceiling_material = world->addMaterial(ceiling);
  std::vector<int> wall_materials, clutter_materials, facade_materials;
  for (int k = 0; k < 6; ++k) wall_materials.push_back(world->addMaterial(randomWall(rng)));
  for (int k = 0; k < 10; ++k) clutter_materials.push_back(world->addMaterial(randomClutter(rng)));
  for (int k = 0; k < 8; ++k) facade_materials.push_back(world->addMaterial(randomFacade(rng)));
  const int foliage = world->addMaterial(randomFoliage(rng));
  auto pick = [&](const std::vector<int>& from) {
    return from[static_cast<std::size_t>(rng.uniformInt(0, static_cast<int>(from.size()) - 1))];
  };
  Material door = randomClutter(rng);
  door.kind = TextureKind::kNoise;
  door.scale = 0.4;
  door.base = 0.3;
  const int door_material = world->addMaterial(door);

  // Floor and ceiling slabs of the corridor legs (centre line, extended over the corners).
  const auto centre = frontageLines(route, 0.0, 1);
  for (std::size_t leg = 0; leg < centre.size(); ++leg) {
    if (!corridor[leg]) continue;
    const double len = centre[leg].length() + 2.0 * half;
    world->addBox(boxOnLine(centre[leg], 0.5 * centre[leg].length(), 0.0, {len, 2.0 * half + 0.4, 0.01}, 0.0,
                            floor_material, floor_material));
    world->addBox(boxOnLine(centre[leg], 0.5 * centre[leg].length(), 0.0, {len, 2.0 * half + 0.4, 0.2},
                            kWallHeight, ceiling_material, ceiling_material));
  }
  for (int side : {1, -1}) {
    const auto walls = frontageLines(route, half, side);
    const auto fronts = frontageLines(route, kCampusOffset, side);
    for (std::size_t leg = 0; leg < walls.size(); ++leg) {
      if (corridor[leg]) {
        const FrontageLine& line = walls[leg];
        const double len = line.length();
        const int wall = pick(wall_materials);
        world->addBox(boxOnLine(line, 0.5 * len, 0.1, {len, 0.2, kWallHeight}, 0.0, wall, wall));
        for (double x = rng.uniform(0.5, 3.0); x < len - 1.5; x += rng.uniform(2.0, 5.0)) {
          if (rng.bernoulli(0.4)) {  // a door, slightly proud of the wall
            world->addBox(boxOnLine(line, x + 0.5, -0.03, {1.0, 0.06, 2.1}, 0.0, door_material, door_material));
            x += 1.0;
          } else {  // a poster or notice board
            const double w = rng.uniform(0.4, 1.4);
            const int m = pick(clutter_materials);
            world->addBox(boxOnLine(line, x + 0.5 * w, -0.02, {w, 0.04, rng.uniform(0.4, 1.0)},
                                    rng.uniform(0.9, 1.6), m, m));
            x += w;
          }
        }
      } else {
        const FrontageLine& line = fronts[leg];
        const double len = line.length();
        for (double x = 0.0; x < len - 3.0;) {
          const double w = std::min(rng.uniform(6.0, 20.0), len - x);
          const int facade = pick(facade_materials);
          world->addBox(boxOnLine(line, x + 0.5 * w, rng.uniform(0.0, 1.0) + 0.5 * kCampusDepthMax,
                                  {w, kCampusDepthMax, rng.uniform(4.0, 15.0)}, 0.0, facade, pick(clutter_materials)));
          x += w + (rng.bernoulli(0.3) ? rng.uniform(2.0, 6.0) : 0.0);
        }
        const FrontageLine& near = walls[leg];
        for (double x = rng.uniform(0.0, 4.0); x < near.length(); x += rng.uniform(4.0, 9.0)) {
          const Eigen::Vector2d c = near.start + x * near.dir + rng.uniform(1.5, 4.0) * near.away;
          const double r = rng.uniform(0.0, 1.0);
          if (r < 0.35) {  // tree
            world->addCylinder({c, rng.uniform(0.12, 0.25), 0.0, 2.6, pick(clutter_materials)});
            world->addCylinder({c, rng.uniform(0.8, 1.4), rng.uniform(2.3, 2.6), rng.uniform(4.0, 6.0), foliage});
          } else if (r < 0.6) {  // lamp post
            world->addCylinder({c, 0.07, 0.0, rng.uniform(3.0, 4.5), pick(clutter_materials)});
          } else {  // bench, bin, planter
            const int m = pick(clutter_materials);
            Box b = boxOnLine(near, x, rng.uniform(1.5, 3.5),
                              {rng.uniform(0.5, 1.8), rng.uniform(0.4, 0.8), rng.uniform(0.4, 1.0)}, 0.0, m, m);
            world->addBox(b);
          }
        }
      }
    }
  }
}

}  // namespace

Scenario generateHandheldScenario(const HandheldOptions& o, double duration_s, std::uint64_t seed) {
  Random rng(mix64(seed ^ 0x4A2DULL));
  const double cross_min = 2.0 * (kCampusOffset + 1.0 + kCampusDepthMax) + 2.0;
  const auto route = staircaseRoute(rng, o.speed_max_mps * (duration_s + 4.0) + 10.0, o.leg_length_min_m,
                                    o.leg_length_max_m, std::max(cross_min, o.leg_length_min_m));
  std::vector<bool> corridor;
  for (std::size_t leg = 0; leg + 1 < route.size(); ++leg) corridor.push_back(rng.bernoulli(o.corridor_probability));
  const RoundedPath path(route, o.turn_radius_m);

  // Walking speed per leg, changed gently (0.3 m/s^2).
  std::vector<double> leg_end, leg_speed;
  double acc = 0.0;
  for (std::size_t leg = 0; leg + 1 < route.size(); ++leg) {
    acc += (route[leg + 1] - route[leg]).norm();
    leg_end.push_back(acc);
    leg_speed.push_back(rng.uniform(o.speed_min_mps, o.speed_max_mps));
  }
  std::vector<double> plan_s;
  double s = 0.0, v = leg_speed.front();
  const double v0 = v;
  const auto steps = static_cast<std::size_t>((duration_s + 2.0) / kPlanDt) + 2;
  for (std::size_t k = 0; k < steps; ++k) {
    plan_s.push_back(s);
    std::size_t leg = 0;
    while (leg + 1 < leg_end.size() && s > leg_end[leg]) ++leg;
    const double target = leg_speed[leg];
    v += std::clamp(target - v, -0.3 * kPlanDt, 0.3 * kPlanDt);
    s += v * kPlanDt;
  }
  const std::uint64_t look_seed = rng.next();

  Scenario scenario;
  buildWalk(&scenario.world, route, corridor, o, rng);
  scenario.world.finalize();

  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  auto pose = [&](double t) {
    double dist;
    if (t <= 0.0) {
      dist = v0 * t;
    } else {
      const double x = t / kPlanDt;
      const auto i = std::min(static_cast<std::size_t>(x), plan_s.size() - 2);
      dist = plan_s[i] + (x - static_cast<double>(i)) * (plan_s[i + 1] - plan_s[i]);
    }
    const double phase = kTwoPi * dist / o.step_length_m;  // one cycle per step
    const double heading = path.heading(dist);
    const Eigen::Vector2d left(-std::sin(heading), std::cos(heading));
    const Eigen::Vector2d xy = path.position(dist) + o.sway_amplitude_m * std::sin(0.5 * phase) * left;
    const double z = o.camera_height_m + o.bob_amplitude_m * std::sin(phase);
    const double look_yaw = 2.0 * (fractalNoise(look_seed, t / 6.0, 0.5, 1.0, 2, 1e-6) - 0.5);
    const double look_pitch = 2.0 * (fractalNoise(look_seed + 1, t / 5.0, 0.5, 1.0, 2, 1e-6) - 0.5);
    const double sway = o.rotation_sway_deg * kDeg;
    const double yaw = heading + o.look_around_deg * kDeg * look_yaw + sway * std::sin(0.5 * phase);
    const double pitch = 0.5 * o.look_around_deg * kDeg * look_pitch + 0.5 * sway * std::sin(phase + 0.6);
    const double roll = sway * std::sin(0.5 * phase + 0.3);
    const Eigen::Quaterniond q = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
    return SE3(q, Eigen::Vector3d(xy.x(), xy.y(), z));
  };
  scenario.trajectory =
      std::make_unique<SplineTrajectory>(SplineTrajectory::fitFromSamples(pose, 0.0, duration_s, o.knot_spacing_s));
  return scenario;
}

}  // namespace ssf::simulator
