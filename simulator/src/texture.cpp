#include "ssf/simulator/texture.h"

#include <algorithm>
#include <cmath>

#include "ssf/simulator/random.h"

namespace ssf::simulator {
namespace {

double clamp01(double x) { return x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x); }

/// Quintic fade: C^2 interpolation between lattice values.
double fade(double t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); }

double valueNoise(std::uint64_t seed, double u, double v) {
  const double fu = std::floor(u);
  const double fv = std::floor(v);
  const auto i = static_cast<std::int64_t>(fu);
  const auto j = static_cast<std::int64_t>(fv);
  const double su = fade(u - fu);
  const double sv = fade(v - fv);
  const double a = hashToUnit(seed, i, j);
  const double b = hashToUnit(seed, i + 1, j);
  const double c = hashToUnit(seed, i, j + 1);
  const double d = hashToUnit(seed, i + 1, j + 1);
  return (a + (b - a) * su) + ((c + (d - c) * su) - (a + (b - a) * su)) * sv;
}

/// Weight of a feature of size `period` seen through a pixel of size `footprint`: 1 when
/// it spans two pixels or more, 0 when it is under one pixel.
double bandWeight(double period, double footprint) { return clamp01(period / footprint - 1.0); }

/// Coverage of the inside of an edge at signed distance d [m] (positive inside), blurred
/// over one footprint.
double edgeCoverage(double d, double footprint) { return clamp01(d / footprint + 0.5); }

/// Blend of a cell shade and its thin border lines (mortar, grout): lines thinner than a
/// pixel fade to their area share instead of vanishing, and the cell shades fade to their
/// mean only when the cells themselves get smaller than a pixel.
double cellsWithLines(double cell_value, double line_value, double inside, double line_width, double line_share,
                      double cell_size, double mean, double fw) {
  const double w = bandWeight(2.0 * line_width, fw);
  const double line_cover = w * (1.0 - edgeCoverage(inside, fw)) + (1.0 - w) * line_share;
  const double value = cell_value + (line_value - cell_value) * line_cover;
  return mean + (value - mean) * bandWeight(cell_size, fw);
}

double bricks(const Material& m, double u, double v, double fw) {
  const double w = m.scale;
  const double h = 0.4 * m.scale;
  const double mortar = 0.12 * h;
  const double row = std::floor(v / h);
  const double shifted = u + (static_cast<std::int64_t>(row) % 2 == 0 ? 0.0 : 0.5 * w);
  const double col = std::floor(shifted / w);
  const double x = shifted - col * w;
  const double y = v - row * h;
  const double inside = std::min(std::min(x, w - x), std::min(y, h - y)) - 0.5 * mortar;
  const double shade = hashToUnit(m.seed, static_cast<std::int64_t>(col), static_cast<std::int64_t>(row));
  const double share = mortar / h + mortar / w;
  return cellsWithLines(0.1 + 0.6 * shade, 0.9, inside, mortar, share, h, 0.4 + 0.5 * share, fw);
}

double tiles(const Material& m, double u, double v, double fw) {
  const double s = m.scale;
  const double grout = 0.04 * s;
  const double cu = std::floor(u / s);
  const double cv = std::floor(v / s);
  const double x = u - cu * s;
  const double y = v - cv * s;
  const double inside = std::min(std::min(x, s - x), std::min(y, s - y)) - 0.5 * grout;
  const double shade = hashToUnit(m.seed, static_cast<std::int64_t>(cu), static_cast<std::int64_t>(cv));
  return cellsWithLines(0.3 + 0.7 * shade, 0.05, inside, grout, 2.0 * grout / s, s, 0.62, fw);
}

double blobs(const Material& m, double u, double v, double fw) {
  const double s = m.scale;
  const double cu = std::floor(u / s);
  const double cv = std::floor(v / s);
  const auto i = static_cast<std::int64_t>(cu);
  const auto j = static_cast<std::int64_t>(cv);
  const std::uint64_t cell_seed = mix64(m.seed ^ 0xB10B5ULL);
  if (hashToUnit(cell_seed, i, j) > 0.8) return 0.5;  // some cells stay empty
  const double x = u - cu * s;
  const double y = v - cv * s;
  const double cx = s * (0.25 + 0.5 * hashToUnit(cell_seed + 1, i, j));
  const double cy = s * (0.25 + 0.5 * hashToUnit(cell_seed + 2, i, j));
  const double room = std::min(std::min(cx, s - cx), std::min(cy, s - cy));
  const double r = room * (0.45 + 0.5 * hashToUnit(cell_seed + 3, i, j));
  const double shade = hashToUnit(cell_seed + 4, i, j) < 0.5 ? 0.05 + 0.2 * hashToUnit(cell_seed + 5, i, j)
                                                              : 0.75 + 0.25 * hashToUnit(cell_seed + 5, i, j);
  const double d = r - std::hypot(x - cx, y - cy);
  const double value = 0.5 + (shade - 0.5) * edgeCoverage(d, fw);
  return 0.5 + (value - 0.5) * bandWeight(2.0 * r, fw);
}

double windows(const Material& m, double u, double v, double fw) {
  const double w = m.scale;
  const double h = 1.1 * m.scale;
  const double cu = std::floor(u / w);
  const double cv = std::floor(v / h);
  const auto i = static_cast<std::int64_t>(cu);
  const auto j = static_cast<std::int64_t>(cv);
  const double x = u - cu * w;
  const double y = v - cv * h;
  const double wall = 0.45 + 0.5 * (fractalNoise(m.seed + 7, u, v, 2.0, 3, fw) - 0.5);
  // The window rectangle, jittered per cell so the facade does not repeat exactly (a
  // repeating grid makes optical flow ambiguous); a frame 0.08 m wide around it.
  const double x0 = (0.12 + 0.15 * hashToUnit(m.seed + 11, i, j)) * w;
  const double x1 = (0.73 + 0.15 * hashToUnit(m.seed + 12, i, j)) * w;
  const double y0 = (0.22 + 0.15 * hashToUnit(m.seed + 13, i, j)) * h;
  const double y1 = (0.75 + 0.15 * hashToUnit(m.seed + 14, i, j)) * h;
  const double inside_outer = std::min(std::min(x - x0, x1 - x), std::min(y - y0, y1 - y));
  const double inside_glass = inside_outer - 0.08;
  const double lit = hashToUnit(m.seed, i, j);
  const double glass = lit > 0.85 ? 0.75 + 0.2 * lit : 0.05 + 0.25 * lit;
  const double frame = 0.92;
  double value = wall + (frame - wall) * edgeCoverage(inside_outer, fw);
  value = value + (glass - value) * edgeCoverage(inside_glass, fw);
  return wall + (value - wall) * bandWeight(0.5 * w, fw);
}

double checker(const Material& m, double u, double v, double fw) {
  const double s = m.scale;
  const double fu = std::floor(u / s);
  const double fv = std::floor(v / s);
  const double eu = std::min(u - fu * s, (fu + 1.0) * s - u);
  const double ev = std::min(v - fv * s, (fv + 1.0) * s - v);
  const double sign_u = (static_cast<std::int64_t>(fu) % 2 == 0 ? 1.0 : -1.0) * clamp01(2.0 * eu / fw);
  const double sign_v = (static_cast<std::int64_t>(fv) % 2 == 0 ? 1.0 : -1.0) * clamp01(2.0 * ev / fw);
  return 0.5 + 0.5 * sign_u * sign_v;
}

}  // namespace

double fractalNoise(std::uint64_t seed, double u, double v, double scale, int octaves, double footprint) {
  double sum = 0.0;
  double norm = 0.0;
  double amplitude = 1.0;
  double period = scale;
  for (int o = 0; o < octaves; ++o) {
    const double weight = bandWeight(period, footprint);
    if (weight > 0.0) {
      const double n = valueNoise(mix64(seed + static_cast<std::uint64_t>(o)), u / period, v / period);
      sum += amplitude * (0.5 + weight * (n - 0.5));
    } else {
      sum += amplitude * 0.5;
    }
    norm += amplitude;
    amplitude *= 0.6;
    period *= 0.5;
  }
  return sum / norm;
}

double evaluateTexture(const Material& m, double u, double v, double footprint) {
  const double fw = std::max(footprint, 1e-6);
  double pattern = 0.5;
  switch (m.kind) {
    case TextureKind::kNoise: {
      const int octaves = std::clamp(static_cast<int>(std::log2(m.scale / m.detail_scale)) + 1, 1, 5);
      // Value noise has a small spread around 0.5: stretch it to use the contrast range.
      pattern = 0.5 + 2.2 * (fractalNoise(m.seed, u, v, m.scale, octaves, fw) - 0.5);
      break;
    }
    case TextureKind::kBricks: pattern = bricks(m, u, v, fw); break;
    case TextureKind::kTiles: pattern = tiles(m, u, v, fw); break;
    case TextureKind::kBlobs: pattern = blobs(m, u, v, fw); break;
    case TextureKind::kWindows: pattern = windows(m, u, v, fw); break;
    case TextureKind::kChecker: return checker(m, u, v, fw);
  }
  double albedo = m.base + m.contrast * (pattern - 0.5);
  if (m.detail > 0.0) {
    albedo += 2.0 * m.detail * (fractalNoise(m.seed ^ 0xD37A11ULL, u, v, 2.0 * m.detail_scale, 2, fw) - 0.5);
  }
  return clamp01(albedo);
}

}  // namespace ssf::simulator
