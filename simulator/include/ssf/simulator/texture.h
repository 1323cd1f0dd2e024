#pragma once
// Procedural textures, evaluated at a hit point in the surface's own 2-D coordinates
// (u, v) [m]: no texture memory, exact at any resolution. Every pattern is band-limited
// by the pixel footprint (the size of one pixel on the surface): noise octaves finer than
// the footprint fade to their mean and sharp edges are blurred over one footprint, so far
// surfaces do not alias into flicker.
#include <cstdint>

#include <Eigen/Core>

namespace ssf::simulator {

enum class TextureKind {
  kNoise,    ///< fractal value noise (several octaves from `scale` down)
  kBricks,   ///< running-bond bricks `scale` wide, half as high, with mortar and per-brick shade
  kTiles,    ///< square tiles `scale` wide with grout lines and per-tile shade
  kBlobs,    ///< one random disc per `scale` cell, random shade
  kWindows,  ///< facade: wall noise with a grid of framed dark windows, cell `scale` wide
  kChecker,  ///< black/white squares `scale` wide (test target: exact saddle corners)
};

/// Appearance of one surface. Albedo = clamp(base + contrast * (pattern - 0.5)
/// + detail * (noise - 0.5)) in [0, 1], then tinted by `tint` for colour images.
struct Material {
  TextureKind kind = TextureKind::kNoise;
  double scale = 1.0;                          ///< pattern period [m]
  double base = 0.5;                           ///< mean albedo [0, 1]
  double contrast = 0.6;                       ///< pattern amplitude [0, 1]
  double detail = 0.15;                        ///< amplitude of fine noise over the pattern [0, 1]
  double detail_scale = 0.1;                   ///< period of the finest detail noise [m]
  Eigen::Vector3d tint = Eigen::Vector3d::Ones();  ///< RGB multiplier for colour images
  std::uint64_t seed = 0;                      ///< pattern randomness
};

/// Albedo in [0, 1] at surface coordinates (u, v) [m]; `footprint` [m] is the pixel size
/// on the surface (> 0).
double evaluateTexture(const Material& material, double u, double v, double footprint);

/// Fractal value noise in [0, 1] (mean 0.5): `octaves` octaves from period `scale` [m]
/// halving each time, octaves finer than `footprint` faded out.
double fractalNoise(std::uint64_t seed, double u, double v, double scale, int octaves, double footprint);

}  // namespace ssf::simulator
