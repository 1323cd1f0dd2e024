#include "ssf/simulator/world.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace ssf::simulator {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Two in-plane unit axes for a plane's texture coordinates.
void planeAxes(const Eigen::Vector3d& n, Eigen::Vector3d* a, Eigen::Vector3d* b) {
  const Eigen::Vector3d helper = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  *a = (helper - n * n.dot(helper)).normalized();
  *b = n.cross(*a);
}

}  // namespace

int World::addMaterial(const Material& material) {
  materials_.push_back(material);
  return static_cast<int>(materials_.size()) - 1;
}

int World::addPlane(const Plane& plane) {
  Plane p = plane;
  p.normal.normalize();
  planes_.push_back(p);
  finalized_ = false;
  return static_cast<int>(planes_.size()) - 1;
}

int World::addBox(const Box& box) {
  Box b = box;
  // A box whose axes are the world's up to a quarter turn about z is stored axis-aligned
  // (half extents swapped), which makes its ray test cheaper; z stays the vertical axis, so
  // textures keep their orientation on the side faces.
  const Eigen::Matrix3d& R = b.R_W_box;
  if (R.col(2).isApprox(Eigen::Vector3d::UnitZ(), 1e-12)) {
    if (std::abs(std::abs(R(0, 0)) - 1.0) < 1e-12) {
      b.R_W_box.setIdentity();
    } else if (std::abs(std::abs(R(1, 0)) - 1.0) < 1e-12) {
      b.R_W_box.setIdentity();
      std::swap(b.half_extents.x(), b.half_extents.y());
    }
  }
  boxes_.push_back(b);
  box_axis_aligned_.push_back(b.R_W_box.isIdentity(0.0));
  finalized_ = false;
  return static_cast<int>(boxes_.size()) - 1;
}

int World::addCylinder(const Cylinder& cylinder) {
  cylinders_.push_back(cylinder);
  finalized_ = false;
  return static_cast<int>(cylinders_.size()) - 1;
}

void World::finalize(double cell_size_m) {
  // x-y bounds of every bounded primitive.
  std::vector<Eigen::AlignedBox2d> bounds;
  std::vector<GridEntry> entries;
  for (std::size_t i = 0; i < boxes_.size(); ++i) {
    const Box& b = boxes_[i];
    const Eigen::Vector3d reach = b.R_W_box.cwiseAbs() * b.half_extents;
    bounds.emplace_back(b.center.head<2>() - reach.head<2>(), b.center.head<2>() + reach.head<2>());
    entries.push_back({PrimitiveKind::kBox, static_cast<int>(i), static_cast<int>(entries.size())});
  }
  for (std::size_t i = 0; i < cylinders_.size(); ++i) {
    const Cylinder& c = cylinders_[i];
    const Eigen::Vector2d r(c.radius, c.radius);
    bounds.emplace_back(c.center_xy - r, c.center_xy + r);
    entries.push_back({PrimitiveKind::kCylinder, static_cast<int>(i), static_cast<int>(entries.size())});
  }
  for (const int m : [&] {
         std::vector<int> used;
         for (const auto& p : planes_) used.push_back(p.material);
         for (const auto& b : boxes_) used.push_back(std::max(b.side_material, b.top_material));
         for (const auto& c : cylinders_) used.push_back(c.material);
         return used;
       }()) {
    if (m < 0 || m >= static_cast<int>(materials_.size())) throw std::invalid_argument("World: bad material index");
  }

  cell_entries_.clear();
  cell_start_.assign(1, 0);
  entry_count_ = entries.size();
  cells_x_ = cells_y_ = 0;
  finalized_ = true;
  if (bounds.empty()) return;

  Eigen::AlignedBox2d all;
  for (const auto& b : bounds) all.extend(b);
  const Eigen::Vector2d size = all.sizes().cwiseMax(1e-3);
  if (cell_size_m <= 0.0) {
    // Twice the 30th-percentile primitive size: small things share few cells, and big ones span a
    // handful. (Sizing by the bounding area fails for long thin worlds such as a route.)
    std::vector<double> extents;
    for (const auto& b : bounds) extents.push_back(b.sizes().maxCoeff());
    const std::size_t q = extents.size() * 3 / 10;
    std::nth_element(extents.begin(), extents.begin() + static_cast<long>(q), extents.end());
    cell_size_m = std::max(2.0 * extents[q], 0.25);
  }
  // At most ~4 million cells.
  cell_size_ = std::max({cell_size_m, 1e-3, std::sqrt(size.x() * size.y() / 4e6)});
  grid_min_ = all.min();
  cells_x_ = std::max(1, static_cast<int>(std::ceil(size.x() / cell_size_)));
  cells_y_ = std::max(1, static_cast<int>(std::ceil(size.y() / cell_size_)));
  std::vector<std::vector<GridEntry>> cells(static_cast<std::size_t>(cells_x_) * cells_y_);
  auto cellIndex = [&](double x, double y, int* i, int* j) {
    *i = std::clamp(static_cast<int>(std::floor((x - grid_min_.x()) / cell_size_)), 0, cells_x_ - 1);
    *j = std::clamp(static_cast<int>(std::floor((y - grid_min_.y()) / cell_size_)), 0, cells_y_ - 1);
  };
  for (std::size_t k = 0; k < bounds.size(); ++k) {
    int i0, j0, i1, j1;
    cellIndex(bounds[k].min().x(), bounds[k].min().y(), &i0, &j0);
    cellIndex(bounds[k].max().x(), bounds[k].max().y(), &i1, &j1);
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) cells[static_cast<std::size_t>(j) * cells_x_ + i].push_back(entries[k]);
    }
  }
  cell_start_.clear();
  cell_start_.reserve(cells.size() + 1);
  for (const auto& cell : cells) {
    cell_start_.push_back(static_cast<int>(cell_entries_.size()));
    cell_entries_.insert(cell_entries_.end(), cell.begin(), cell.end());
  }
  cell_start_.push_back(static_cast<int>(cell_entries_.size()));
}

void World::intersectBox(int index, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_min,
                         double* best_t, RayHit* hit) const {
  const Box& box = boxes_[static_cast<std::size_t>(index)];
  const bool aligned = box_axis_aligned_[static_cast<std::size_t>(index)];
  const Eigen::Vector3d lo = aligned ? Eigen::Vector3d(origin - box.center)
                                     : Eigen::Vector3d(box.R_W_box.transpose() * (origin - box.center));
  const Eigen::Vector3d ld = aligned ? dir : Eigen::Vector3d(box.R_W_box.transpose() * dir);
  double t_near = -kInf, t_far = kInf;
  int near_axis = -1, far_axis = -1;
  for (int a = 0; a < 3; ++a) {
    const double h = box.half_extents(a);
    if (std::abs(ld(a)) < 1e-15) {
      if (std::abs(lo(a)) > h) return;
      continue;
    }
    const double inv = 1.0 / ld(a);
    double t1 = (-h - lo(a)) * inv;
    double t2 = (h - lo(a)) * inv;
    if (t1 > t2) std::swap(t1, t2);
    if (t1 > t_near) {
      t_near = t1;
      near_axis = a;
    }
    if (t2 < t_far) {
      t_far = t2;
      far_axis = a;
    }
    if (t_near > t_far) return;
  }
  double t;
  int axis;
  if (t_near > t_min) {
    t = t_near;
    axis = near_axis;
  } else if (t_far > t_min) {  // origin inside the box: show the inside of its faces
    t = t_far;
    axis = far_axis;
  } else {
    return;
  }
  if (t >= *best_t || axis < 0) return;
  *best_t = t;
  const Eigen::Vector3d q = lo + t * ld;
  Eigen::Vector3d n_local = Eigen::Vector3d::Zero();
  n_local(axis) = ld(axis) > 0.0 ? -1.0 : 1.0;
  const int b = axis == 0 ? 1 : 0;
  const int c = axis == 2 ? 1 : 2;
  hit->distance = t;
  hit->normal_W = aligned ? n_local : Eigen::Vector3d(box.R_W_box * n_local);
  hit->uv = Eigen::Vector2d(q(b) + box.half_extents(b), q(c) + box.half_extents(c));
  // Opposite faces get different texture offsets, so they do not look mirrored.
  if (n_local(axis) < 0.0) hit->uv.x() += 17.0;
  hit->material = axis == 2 ? box.top_material : box.side_material;
  hit->primitive = {PrimitiveKind::kBox, index};
}

void World::intersectCylinder(int index, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_min,
                              double* best_t, RayHit* hit) const {
  const Cylinder& cyl = cylinders_[static_cast<std::size_t>(index)];
  const double ox = origin.x() - cyl.center_xy.x();
  const double oy = origin.y() - cyl.center_xy.y();
  const double a = dir.x() * dir.x() + dir.y() * dir.y();
  if (a > 1e-15) {
    const double b = ox * dir.x() + oy * dir.y();
    const double c = ox * ox + oy * oy - cyl.radius * cyl.radius;
    const double disc = b * b - a * c;
    if (disc >= 0.0) {
      const double t = (-b - std::sqrt(disc)) / a;
      if (t > t_min && t < *best_t) {
        const double z = origin.z() + t * dir.z();
        if (z >= cyl.z_min && z <= cyl.z_max) {
          const double x = ox + t * dir.x();
          const double y = oy + t * dir.y();
          *best_t = t;
          hit->distance = t;
          hit->normal_W = Eigen::Vector3d(x, y, 0.0) / cyl.radius;
          hit->uv = Eigen::Vector2d(std::atan2(y, x) * cyl.radius, z);
          hit->material = cyl.material;
          hit->primitive = {PrimitiveKind::kCylinder, index};
          return;
        }
      }
    }
  }
  if (dir.z() < 0.0 && origin.z() > cyl.z_max) {  // the top cap
    const double t = (cyl.z_max - origin.z()) / dir.z();
    if (t > t_min && t < *best_t) {
      const double x = ox + t * dir.x();
      const double y = oy + t * dir.y();
      if (x * x + y * y <= cyl.radius * cyl.radius) {
        *best_t = t;
        hit->distance = t;
        hit->normal_W = Eigen::Vector3d::UnitZ();
        hit->uv = Eigen::Vector2d(x, y);
        hit->material = cyl.material;
        hit->primitive = {PrimitiveKind::kCylinder, index};
      }
    }
  }
}

std::optional<RayHit> World::intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                                       double max_distance) const {
  if (!finalized_) throw std::logic_error("World::intersect: call finalize() first");
  constexpr double kMinT = 1e-6;
  double best_t = max_distance;
  RayHit hit;
  for (std::size_t k = 0; k < planes_.size(); ++k) {
    const Plane& p = planes_[k];
    const double denom = p.normal.dot(dir);
    if (denom >= 0.0) continue;  // one-sided: seen from the normal's side only
    const double t = (p.offset - p.normal.dot(origin)) / denom;
    if (t > kMinT && t < best_t) {
      best_t = t;
      const Eigen::Vector3d x = origin + t * dir;
      Eigen::Vector3d a, b;
      planeAxes(p.normal, &a, &b);
      hit.distance = t;
      hit.normal_W = p.normal;
      hit.uv = Eigen::Vector2d(a.dot(x), b.dot(x));
      hit.material = p.material;
      hit.primitive = {PrimitiveKind::kPlane, static_cast<int>(k)};
    }
  }

  if (cells_x_ > 0) {
    // Clip the ray to the grid's x-y rectangle.
    const Eigen::Vector2d grid_max = grid_min_ + cell_size_ * Eigen::Vector2d(cells_x_, cells_y_);
    double t0 = kMinT, t1 = best_t;
    for (int a = 0; a < 2; ++a) {
      if (std::abs(dir(a)) < 1e-15) {
        if (origin(a) < grid_min_(a) || origin(a) > grid_max(a)) t1 = -1.0;
        continue;
      }
      double ta = (grid_min_(a) - origin(a)) / dir(a);
      double tb = (grid_max(a) - origin(a)) / dir(a);
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
    if (t0 < t1) {
      const Eigen::Vector3d start = origin + t0 * dir;
      int i = std::clamp(static_cast<int>(std::floor((start.x() - grid_min_.x()) / cell_size_)), 0, cells_x_ - 1);
      int j = std::clamp(static_cast<int>(std::floor((start.y() - grid_min_.y()) / cell_size_)), 0, cells_y_ - 1);
      const int step_i = dir.x() > 0.0 ? 1 : -1;
      const int step_j = dir.y() > 0.0 ? 1 : -1;
      const double delta_i = std::abs(dir.x()) > 1e-15 ? cell_size_ / std::abs(dir.x()) : kInf;
      const double delta_j = std::abs(dir.y()) > 1e-15 ? cell_size_ / std::abs(dir.y()) : kInf;
      auto boundary = [&](int a, int cell, int step) {
        if (std::abs(dir(a)) <= 1e-15) return kInf;
        const double edge = grid_min_(a) + cell_size_ * (cell + (step > 0 ? 1 : 0));
        return (edge - origin(a)) / dir(a);
      };
      double next_i = boundary(0, i, step_i);
      double next_j = boundary(1, j, step_j);
      // Primitives spanning several cells are tested once per ray: a per-thread stamp
      // per entry (skipping a repeat cannot change the result, so this stays pure).
      thread_local std::vector<std::uint32_t> stamps;
      thread_local std::uint32_t ray_stamp = 0;
      thread_local const World* stamped_world = nullptr;
      if (stamped_world != this || stamps.size() != entry_count_ || ray_stamp == UINT32_MAX) {
        stamps.assign(entry_count_, 0);
        ray_stamp = 0;
        stamped_world = this;
      }
      ++ray_stamp;
      while (true) {
        const int c = j * cells_x_ + i;
        for (int e = cell_start_[static_cast<std::size_t>(c)]; e < cell_start_[static_cast<std::size_t>(c) + 1]; ++e) {
          const GridEntry& entry = cell_entries_[static_cast<std::size_t>(e)];
          std::uint32_t& stamp = stamps[static_cast<std::size_t>(entry.slot)];
          if (stamp == ray_stamp) continue;
          stamp = ray_stamp;
          if (entry.kind == PrimitiveKind::kBox) {
            intersectBox(entry.index, origin, dir, kMinT, &best_t, &hit);
          } else {
            intersectCylinder(entry.index, origin, dir, kMinT, &best_t, &hit);
          }
        }
        const double cell_exit = std::min(next_i, next_j);
        if (best_t <= cell_exit || cell_exit >= t1) break;
        if (next_i < next_j) {
          i += step_i;
          next_i += delta_i;
          if (i < 0 || i >= cells_x_) break;
        } else {
          j += step_j;
          next_j += delta_j;
          if (j < 0 || j >= cells_y_) break;
        }
      }
    }
  }
  if (hit.primitive.kind == PrimitiveKind::kNone) return std::nullopt;
  return hit;
}

std::vector<Landmark> World::landmarks() const {
  std::vector<Landmark> out;
  for (std::size_t k = 0; k < boxes_.size(); ++k) {
    const Box& b = boxes_[k];
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d sign((corner & 1) ? 1.0 : -1.0, (corner & 2) ? 1.0 : -1.0, (corner & 4) ? 1.0 : -1.0);
      out.push_back({b.center + b.R_W_box * sign.cwiseProduct(b.half_extents),
                     {PrimitiveKind::kBox, static_cast<int>(k)}});
    }
  }
  return out;
}

}  // namespace ssf::simulator
