// MAV profile: a room or hall (floor, ceiling, four walls with posters, furniture along
// the walls, clutter on the floor) and an agile flight in its free middle: each axis a
// sum of three sinusoids inside the free box, yaw likewise, attitude tilted along the
// acceleration as a quadrotor's thrust must be. The motion is slowed down in time until
// the speed and body rate stay under their limits.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ssf/simulator/material_library.h"
#include "ssf/simulator/scenario.h"
#include "ssf/simulator/spline_trajectory.h"

namespace ssf::simulator {
namespace {

struct Sinusoids {
  Eigen::Vector3d amplitude[3], omega[3], phase[3];  // per term: x, y, z components
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double yaw_amp[3] = {0, 0, 0}, yaw_omega[3] = {0, 0, 0}, yaw_phase[3] = {0, 0, 0};
  double yaw_drift = 0.0;  ///< [rad/s]
  double time_scale = 1.0; ///< < 1 slows the motion down

  void position(double t, Eigen::Vector3d* p, Eigen::Vector3d* acc) const {
    const double tau = time_scale * t;
    *p = centre;
    acc->setZero();
    for (int k = 0; k < 3; ++k) {
      for (int a = 0; a < 3; ++a) {
        const double arg = omega[k](a) * tau + phase[k](a);
        (*p)(a) += amplitude[k](a) * std::sin(arg);
        (*acc)(a) -= amplitude[k](a) * omega[k](a) * omega[k](a) * time_scale * time_scale * std::sin(arg);
      }
    }
  }
  double yaw(double t) const {
    const double tau = time_scale * t;
    double y = yaw_drift * tau;
    for (int k = 0; k < 3; ++k) y += yaw_amp[k] * std::sin(yaw_omega[k] * tau + yaw_phase[k]);
    return y;
  }
  SE3 pose(double t) const {
    Eigen::Vector3d p, acc;
    position(t, &p, &acc);
    // Thrust along body z: z_B parallel to (acc - g); yaw sets the heading of body x.
    const Eigen::Vector3d z_b = (acc + Eigen::Vector3d(0.0, 0.0, 9.81)).normalized();
    const double psi = yaw(t);
    const Eigen::Vector3d x_c(std::cos(psi), std::sin(psi), 0.0);
    const Eigen::Vector3d y_b = z_b.cross(x_c).normalized();
    const Eigen::Vector3d x_b = y_b.cross(z_b);
    Eigen::Matrix3d R;
    R << x_b, y_b, z_b;
    return SE3(R, p);
  }
};

void buildRoom(World* world, const Eigen::Vector3d& size, const MavOptions& o, Random& rng) {
  const double L = size.x(), W = size.y(), H = size.z();
  world->addPlane({Eigen::Vector3d::UnitZ(), 0.0, world->addMaterial(randomFloor(rng))});
  Material ceiling = randomFloor(rng);
  ceiling.kind = TextureKind::kTiles;
  ceiling.scale = rng.uniform(0.6, 1.2);
  ceiling.base = 0.7;
  world->addPlane({-Eigen::Vector3d::UnitZ(), -H, world->addMaterial(ceiling)});
  constexpr double kThick = 0.3;
  const Eigen::Vector3d centres[4] = {{-0.5 * kThick, 0.5 * W, 0.5 * H},
                                      {L + 0.5 * kThick, 0.5 * W, 0.5 * H},
                                      {0.5 * L, -0.5 * kThick, 0.5 * H},
                                      {0.5 * L, W + 0.5 * kThick, 0.5 * H}};
  const Eigen::Vector3d halves[4] = {{0.5 * kThick, 0.5 * W + kThick, 0.5 * H},
                                     {0.5 * kThick, 0.5 * W + kThick, 0.5 * H},
                                     {0.5 * L + kThick, 0.5 * kThick, 0.5 * H},
                                     {0.5 * L + kThick, 0.5 * kThick, 0.5 * H}};
  for (int k = 0; k < 4; ++k) {
    Box wall;
    wall.center = centres[k];
    wall.half_extents = halves[k];
    wall.side_material = wall.top_material = world->addMaterial(randomWall(rng));
    world->addBox(wall);
  }
  // Points along the walls: wall k, position along it, inward normal.
  auto wallPoint = [&](int k, double along, Eigen::Vector2d* p, Eigen::Vector2d* inward, double* wall_len) {
    switch (k) {
      case 0: *p = {0.0, along * W}; *inward = {1, 0}; *wall_len = W; break;
      case 1: *p = {L, along * W}; *inward = {-1, 0}; *wall_len = W; break;
      case 2: *p = {along * L, 0.0}; *inward = {0, 1}; *wall_len = L; break;
      default: *p = {along * L, W}; *inward = {0, -1}; *wall_len = L; break;
    }
  };
  // Posters: thin high-contrast panels on the walls.
  for (int n = 0; n < 16; ++n) {
    Eigen::Vector2d p, inward;
    double len;
    const int k = rng.uniformInt(0, 3);
    wallPoint(k, rng.uniform(0.1, 0.9), &p, &inward, &len);
    Box poster;
    const double w = rng.uniform(0.5, 1.6), h = rng.uniform(0.5, 1.2);
    poster.center << p + 0.02 * inward, rng.uniform(1.0, H - 1.0);
    poster.R_W_box.col(0) << inward, 0.0;
    poster.R_W_box.col(1) << -inward.y(), inward.x(), 0.0;
    poster.R_W_box.col(2) = Eigen::Vector3d::UnitZ();
    poster.half_extents = Eigen::Vector3d(0.02, 0.5 * w, 0.5 * h);
    poster.side_material = poster.top_material = world->addMaterial(randomClutter(rng));
    world->addBox(poster);
  }
  std::vector<int> clutter_materials;
  for (int k = 0; k < 10; ++k) clutter_materials.push_back(world->addMaterial(randomClutter(rng)));
  auto clutterMaterial = [&] { return clutter_materials[static_cast<std::size_t>(rng.uniformInt(0, 9))]; };
  // Furniture against the walls: shelves, cabinets, crates.
  for (int n = 0; n < static_cast<int>(o.furniture_count); ++n) {
    Eigen::Vector2d p, inward;
    double len;
    wallPoint(rng.uniformInt(0, 3), rng.uniform(0.05, 0.95), &p, &inward, &len);
    const double depth = rng.uniform(0.4, 1.2), width = rng.uniform(0.6, 2.0), height = rng.uniform(0.4, 2.2);
    Box b;
    b.center << p + (0.5 * depth + 0.05) * inward, 0.5 * height;
    const double yaw = std::atan2(inward.y(), inward.x()) + rng.uniform(-0.15, 0.15);
    b.R_W_box = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    b.half_extents = Eigen::Vector3d(0.5 * depth, 0.5 * width, 0.5 * height);
    b.side_material = clutterMaterial();
    b.top_material = clutterMaterial();
    world->addBox(b);
  }
  // Low clutter anywhere on the floor (the MAV flies above 0.9 m), and a few pillars.
  for (int n = 0; n < static_cast<int>(o.clutter_count); ++n) {
    const Eigen::Vector2d c(rng.uniform(0.5, L - 0.5), rng.uniform(0.5, W - 0.5));
    if (rng.bernoulli(0.75)) {
      const double s = rng.uniform(0.15, 0.6);
      Box b;
      b.center << c, 0.5 * s;
      b.R_W_box = Eigen::AngleAxisd(rng.uniform(0.0, 3.14), Eigen::Vector3d::UnitZ()).toRotationMatrix();
      b.half_extents = 0.5 * Eigen::Vector3d(s * rng.uniform(0.7, 1.5), s * rng.uniform(0.7, 1.5), s);
      b.side_material = clutterMaterial();
      b.top_material = clutterMaterial();
      world->addBox(b);
    } else {
      world->addCylinder({c, rng.uniform(0.1, 0.3), 0.0, rng.uniform(0.3, 0.7), clutterMaterial()});
    }
  }
}

}  // namespace

Scenario generateMavScenario(const MavOptions& o, double duration_s, std::uint64_t seed) {
  Random rng(mix64(seed ^ 0x3A7ULL));
  const Eigen::Vector3d size(rng.uniform(o.room_size_min_m, o.room_size_max_m),
                             rng.uniform(o.room_size_min_m, o.room_size_max_m),
                             rng.uniform(o.room_height_min_m, o.room_height_max_m));
  Scenario scenario;
  buildRoom(&scenario.world, size, o, rng);
  scenario.world.finalize();

  // Free flight volume: clear of the furniture (<= 1.25 m deep) and of the floor clutter.
  const Eigen::Vector3d lo(2.0, 2.0, 0.9), hi(size.x() - 2.0, size.y() - 2.0, size.z() - 0.7);
  Sinusoids motion;
  motion.centre = 0.5 * (lo + hi);
  const Eigen::Vector3d half = 0.5 * (hi - lo);
  double weights[3] = {rng.uniform(0.4, 0.6), rng.uniform(0.2, 0.35), 0.0};
  weights[2] = 1.0 - weights[0] - weights[1];
  for (int k = 0; k < 3; ++k) {
    for (int a = 0; a < 3; ++a) {
      motion.amplitude[k](a) = weights[k] * half(a);
      motion.omega[k](a) = kTwoPi * rng.uniform(0.06, 0.2) * (1.0 + k);
      motion.phase[k](a) = rng.uniform(0.0, kTwoPi);
    }
    motion.yaw_amp[k] = rng.uniform(0.3, 0.8) / (1.0 + k);
    motion.yaw_omega[k] = kTwoPi * rng.uniform(0.05, 0.2) * (1.0 + k);
    motion.yaw_phase[k] = rng.uniform(0.0, kTwoPi);
  }
  motion.yaw_drift = rng.uniform(-0.3, 0.3);
  // Slow the motion until the fitted spline keeps within the limits.
  SplineTrajectory spline = SplineTrajectory::fitFromSamples([&](double t) { return motion.pose(t); }, 0.0,
                                                             duration_s, o.knot_spacing_s);
  for (int iteration = 0; iteration < 12; ++iteration) {
    double v_max = 0.0, w_max = 0.0;
    for (double t = 0.0; t <= duration_s; t += 0.02) {
      const KinematicState s = spline.evaluate(t);
      v_max = std::max(v_max, s.v_W.norm());
      w_max = std::max(w_max, s.omega_B.norm());
    }
    const double ratio = std::max(v_max / o.speed_max_mps, w_max / o.angular_rate_max_radps);
    if (ratio <= 1.0) break;
    motion.time_scale /= std::max(1.02, 0.5 * (ratio + 1.0));
    spline = SplineTrajectory::fitFromSamples([&](double t) { return motion.pose(t); }, 0.0, duration_s,
                                              o.knot_spacing_s);
  }
  scenario.trajectory = std::make_unique<SplineTrajectory>(std::move(spline));
  return scenario;
}

}  // namespace ssf::simulator
