#pragma once
// A 3-D world of analytic primitives — infinite planes, oriented boxes, vertical
// cylinders — each with a procedural material, and the ray query the renderer needs.
//
// Frames: W world, z up (gravity (0, 0, -9.81)). Boxes and cylinders are found through a
// uniform 2-D grid over x-y (worlds here are 2.5-D: a ground plus structures standing on
// it), built by finalize(); planes are tested for every ray.
//
// Surface coordinates (u, v) [m] given to the texture: planes use two fixed in-plane axes;
// a box face uses its two face axes measured from the face's corner; a cylinder uses arc
// length and height on its side and x-y on its top.
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ssf/simulator/texture.h"

namespace ssf::simulator {

struct Plane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< unit, points to the visible side
  double offset = 0.0;                                ///< plane: normal . x = offset [m]
  int material = 0;                                   ///< index into World::materials()
};

/// A box whose axes are the world's up to a quarter turn about z is stored axis-aligned
/// by World::addBox (the boxes() list then shows R = I and swapped half extents).
struct Box {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();        ///< [m] in W
  Eigen::Matrix3d R_W_box = Eigen::Matrix3d::Identity();   ///< box axes in W
  Eigen::Vector3d half_extents = Eigen::Vector3d::Ones();  ///< [m] along the box axes
  int side_material = 0;  ///< the four faces along the box x, y axes
  int top_material = 0;   ///< the two faces along the box z axis
};

struct Cylinder {
  Eigen::Vector2d center_xy = Eigen::Vector2d::Zero();  ///< axis position [m]
  double radius = 0.1;                                  ///< [m]
  double z_min = 0.0, z_max = 3.0;                      ///< [m]
  int material = 0;
};

/// Which primitive a point belongs to: kind and index in the world's list.
enum class PrimitiveKind : std::uint8_t { kNone, kPlane, kBox, kCylinder };
struct PrimitiveId {
  PrimitiveKind kind = PrimitiveKind::kNone;
  int index = -1;
  bool operator==(const PrimitiveId& o) const { return kind == o.kind && index == o.index; }
};

/// Nearest intersection along a ray.
struct RayHit {
  double distance = 0.0;                             ///< along the (unit) ray direction [m]
  Eigen::Vector3d normal_W = Eigen::Vector3d::Zero();  ///< unit, facing the ray
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();        ///< surface coordinates [m]
  int material = 0;
  PrimitiveId primitive;
};

/// A ground-truth 3-D point with a known image signature (a box corner).
struct Landmark {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< [m]
  PrimitiveId primitive;                          ///< the primitive it lies on
};

class World {
 public:
  int addMaterial(const Material& material);
  int addPlane(const Plane& plane);
  int addBox(const Box& box);
  int addCylinder(const Cylinder& cylinder);
  /// Builds the acceleration grid; call after the last add*() and before intersect().
  /// `cell_size_m` <= 0 picks a size giving about two primitives per cell.
  void finalize(double cell_size_m = 0.0);

  /// Nearest hit of the ray origin + t dir, t in (1e-6, max_distance]; `dir` unit length.
  std::optional<RayHit> intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                                  double max_distance) const;

  /// Box corners (8 per box, whether or not another primitive hides them).
  std::vector<Landmark> landmarks() const;

  const std::vector<Material>& materials() const { return materials_; }
  const std::vector<Plane>& planes() const { return planes_; }
  const std::vector<Box>& boxes() const { return boxes_; }
  const std::vector<Cylinder>& cylinders() const { return cylinders_; }

 private:
  struct GridEntry {
    PrimitiveKind kind;
    int index;
    int slot;  ///< unique over boxes and cylinders (for the per-ray test stamps)
  };
  void intersectBox(int index, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_min,
                    double* best_t, RayHit* hit) const;
  void intersectCylinder(int index, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_min,
                         double* best_t, RayHit* hit) const;

  std::vector<Material> materials_;
  std::vector<Plane> planes_;
  std::vector<Box> boxes_;
  std::vector<bool> box_axis_aligned_;
  std::vector<Cylinder> cylinders_;

  // Uniform x-y grid: cell (i, j) lists entries cell_start_[c] .. cell_start_[c + 1].
  bool finalized_ = false;
  Eigen::Vector2d grid_min_ = Eigen::Vector2d::Zero();
  double cell_size_ = 1.0;
  int cells_x_ = 0, cells_y_ = 0;
  std::vector<int> cell_start_;
  std::vector<GridEntry> cell_entries_;
  std::size_t entry_count_ = 0;
};

}  // namespace ssf::simulator
