#include "ssf/simulator/rounded_path.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ssf::simulator {
namespace {

constexpr double kPi = 3.14159265358979323846;

double wrapAngle(double a) {
  while (a > kPi) a -= 2.0 * kPi;
  while (a < -kPi) a += 2.0 * kPi;
  return a;
}

}  // namespace

RoundedPath::RoundedPath(std::vector<Eigen::Vector2d> waypoints, double corner_radius)
    : waypoints_(std::move(waypoints)) {
  if (waypoints_.size() < 2) throw std::invalid_argument("RoundedPath: need at least 2 waypoints");
  const std::size_t n = waypoints_.size();
  // Tangent distance of each interior corner from its waypoint.
  std::vector<double> cut(n, 0.0), turn(n, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const Eigen::Vector2d a = waypoints_[i] - waypoints_[i - 1];
    const Eigen::Vector2d b = waypoints_[i + 1] - waypoints_[i];
    if (a.norm() < 1e-9 || b.norm() < 1e-9) throw std::invalid_argument("RoundedPath: repeated waypoint");
    turn[i] = wrapAngle(std::atan2(b.y(), b.x()) - std::atan2(a.y(), a.x()));
    cut[i] = corner_radius * std::tan(0.5 * std::abs(turn[i]));
  }
  for (std::size_t i = 1; i + 1 < n; ++i) {  // legs must hold both cuts
    const double max_cut = 0.5 * std::min((waypoints_[i] - waypoints_[i - 1]).norm(),
                                          (waypoints_[i + 1] - waypoints_[i]).norm());
    cut[i] = std::min(cut[i], max_cut);
  }
  double s = 0.0;
  Eigen::Vector2d cursor = waypoints_[0];
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const Eigen::Vector2d dir = (waypoints_[i + 1] - waypoints_[i]).normalized();
    const double heading = std::atan2(dir.y(), dir.x());
    const Eigen::Vector2d line_end = waypoints_[i + 1] - cut[i + 1] * dir;
    Piece line;
    line.s0 = s;
    line.start = cursor;
    line.heading0 = heading;
    line.length = (line_end - cursor).norm();
    pieces_.push_back(line);
    s += line.length;
    cursor = line_end;
    if (i + 2 < n && std::abs(turn[i + 1]) > 1e-9) {
      const double radius = cut[i + 1] / std::tan(0.5 * std::abs(turn[i + 1]));
      Piece arc;
      arc.s0 = s;
      arc.start = cursor;
      arc.heading0 = heading;
      arc.curvature = (turn[i + 1] > 0 ? 1.0 : -1.0) / radius;
      arc.length = radius * std::abs(turn[i + 1]);
      pieces_.push_back(arc);
      s += arc.length;
      const Eigen::Vector2d next_dir = (waypoints_[i + 2] - waypoints_[i + 1]).normalized();
      cursor = waypoints_[i + 1] + cut[i + 1] * next_dir;
    }
  }
  length_ = s;
}

const RoundedPath::Piece& RoundedPath::pieceAt(double s) const {
  auto it = std::upper_bound(pieces_.begin(), pieces_.end(), s,
                             [](double value, const Piece& p) { return value < p.s0; });
  if (it == pieces_.begin()) return pieces_.front();
  return *(it - 1);
}

Eigen::Vector2d RoundedPath::position(double s) const {
  const double sc = std::clamp(s, 0.0, length_);
  const Piece& p = pieceAt(sc);
  const double d = sc - p.s0;
  Eigen::Vector2d x;
  if (p.curvature == 0.0) {
    x = p.start + d * Eigen::Vector2d(std::cos(p.heading0), std::sin(p.heading0));
  } else {
    const double r = 1.0 / p.curvature;
    const double h = p.heading0 + d * p.curvature;
    x = p.start + r * Eigen::Vector2d(std::sin(h) - std::sin(p.heading0), std::cos(p.heading0) - std::cos(h));
  }
  // Straight continuation beyond the ends.
  const double extra = s - sc;
  if (extra != 0.0) {
    const double h = heading(sc);
    x += extra * Eigen::Vector2d(std::cos(h), std::sin(h));
  }
  return x;
}

double RoundedPath::heading(double s) const {
  const double sc = std::clamp(s, 0.0, length_);
  const Piece& p = pieceAt(sc);
  return p.heading0 + (sc - p.s0) * p.curvature;
}

double RoundedPath::curvature(double s) const {
  if (s < 0.0 || s > length_) return 0.0;
  return pieceAt(s).curvature;
}

std::vector<std::pair<double, double>> RoundedPath::arcs() const {
  std::vector<std::pair<double, double>> out;
  for (const Piece& p : pieces_) {
    if (p.curvature != 0.0) out.emplace_back(p.s0, p.s0 + p.length);
  }
  return out;
}

}  // namespace ssf::simulator
