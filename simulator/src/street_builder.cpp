#include "street_builder.h"

#include <algorithm>

namespace ssf::simulator {

std::vector<Eigen::Vector2d> staircaseRoute(Random& rng, double min_length, double leg_min, double leg_max,
                                            double cross_leg_min) {
  std::vector<Eigen::Vector2d> points{Eigen::Vector2d::Zero()};
  Eigen::Vector2d dir = Eigen::Vector2d::UnitX();
  double total = 0.0;
  while (total < min_length) {
    double leg = rng.uniform(leg_min, leg_max);
    if (dir.x() < 0.5) leg = std::max(leg, cross_leg_min + rng.uniform(0.0, 0.3 * cross_leg_min));
    points.push_back(points.back() + leg * dir);
    total += leg;
    if (dir.x() > 0.5) {
      dir = rng.bernoulli(0.5) ? Eigen::Vector2d::UnitY() : Eigen::Vector2d(0.0, -1.0);
    } else {
      dir = Eigen::Vector2d::UnitX();
    }
  }
  return points;
}

std::vector<FrontageLine> frontageLines(const std::vector<Eigen::Vector2d>& waypoints, double offset, int side) {
  const std::size_t n = waypoints.size();
  std::vector<Eigen::Vector2d> normals;  // left normal of each leg
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const Eigen::Vector2d d = (waypoints[i + 1] - waypoints[i]).normalized();
    normals.emplace_back(-d.y(), d.x());
  }
  auto vertex = [&](std::size_t i) -> Eigen::Vector2d {
    if (i == 0) return waypoints[0] + side * offset * normals.front();
    if (i + 1 == n) return waypoints[i] + side * offset * normals.back();
    const Eigen::Vector2d& a = normals[i - 1];
    const Eigen::Vector2d& b = normals[i];
    return waypoints[i] + side * offset * (a + b) / (1.0 + a.dot(b));
  };
  std::vector<FrontageLine> lines;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    FrontageLine line;
    line.start = vertex(i);
    line.end = vertex(i + 1);
    line.dir = (waypoints[i + 1] - waypoints[i]).normalized();
    line.away = side * normals[i];
    lines.push_back(line);
  }
  return lines;
}

Box boxOnLine(const FrontageLine& line, double along, double out, const Eigen::Vector3d& size, double z0,
              int side_material, int top_material) {
  Box box;
  const Eigen::Vector2d c = line.start + along * line.dir + out * line.away;
  box.center = Eigen::Vector3d(c.x(), c.y(), z0 + 0.5 * size.z());
  box.R_W_box.col(0) << line.dir, 0.0;
  box.R_W_box.col(1) << -line.dir.y(), line.dir.x(), 0.0;
  box.R_W_box.col(2) = Eigen::Vector3d::UnitZ();
  box.half_extents = 0.5 * size;
  box.side_material = side_material;
  box.top_material = top_material;
  return box;
}

}  // namespace ssf::simulator
