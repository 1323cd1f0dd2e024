#include "ssf/simulator/material_library.h"

#include <algorithm>

namespace ssf::simulator {
namespace {

Eigen::Vector3d tintAround(Random& rng, const Eigen::Vector3d& centre, double spread) {
  Eigen::Vector3d t;
  for (int i = 0; i < 3; ++i) t(i) = std::clamp(centre(i) + rng.uniform(-spread, spread), 0.2, 1.2);
  return t;
}

}  // namespace

Material randomFacade(Random& rng) {
  Material m;
  m.seed = rng.next();
  const double pick = rng.uniform();
  if (pick < 0.35) {
    m.kind = TextureKind::kBricks;
    m.scale = rng.uniform(0.22, 0.4);
    m.base = rng.uniform(0.4, 0.6);
    m.contrast = rng.uniform(0.5, 0.8);
    m.tint = tintAround(rng, {1.05, 0.75, 0.6}, 0.1);
  } else if (pick < 0.8) {
    m.kind = TextureKind::kWindows;
    m.scale = rng.uniform(2.5, 4.0);
    m.base = rng.uniform(0.45, 0.6);
    m.contrast = rng.uniform(0.7, 0.95);
    m.tint = tintAround(rng, {0.95, 0.95, 0.95}, 0.12);
  } else {
    m.kind = TextureKind::kNoise;
    m.scale = rng.uniform(2.0, 5.0);
    m.base = rng.uniform(0.45, 0.65);
    m.contrast = rng.uniform(0.5, 0.8);
    m.tint = tintAround(rng, {0.95, 0.9, 0.8}, 0.1);
  }
  m.detail = rng.uniform(0.08, 0.15);
  m.detail_scale = 0.05;
  return m;
}

Material randomPavement(Random& rng) {
  Material m;
  m.seed = rng.next();
  m.kind = TextureKind::kNoise;
  m.scale = rng.uniform(3.0, 6.0);
  m.base = rng.uniform(0.35, 0.45);
  m.contrast = rng.uniform(0.5, 0.7);
  m.detail = 0.12;
  m.detail_scale = 0.04;
  m.tint = tintAround(rng, {0.9, 0.9, 0.95}, 0.05);
  return m;
}

Material randomFloor(Random& rng) {
  Material m;
  m.seed = rng.next();
  if (rng.bernoulli(0.6)) {
    m.kind = TextureKind::kTiles;
    m.scale = rng.uniform(0.4, 0.8);
    m.contrast = rng.uniform(0.5, 0.8);
  } else {
    m.kind = TextureKind::kNoise;
    m.scale = rng.uniform(1.0, 3.0);
    m.contrast = rng.uniform(0.6, 0.9);
  }
  m.base = rng.uniform(0.4, 0.6);
  m.detail = 0.12;
  m.detail_scale = 0.03;
  m.tint = tintAround(rng, {0.9, 0.85, 0.75}, 0.15);
  return m;
}

Material randomWall(Random& rng) {
  Material m;
  m.seed = rng.next();
  const double pick = rng.uniform();
  if (pick < 0.3) {
    m.kind = TextureKind::kBricks;
    m.scale = rng.uniform(0.2, 0.35);
    m.contrast = rng.uniform(0.5, 0.8);
  } else if (pick < 0.65) {
    m.kind = TextureKind::kBlobs;
    m.scale = rng.uniform(0.3, 0.8);
    m.contrast = rng.uniform(0.8, 1.0);
  } else {
    m.kind = TextureKind::kNoise;
    m.scale = rng.uniform(1.0, 2.5);
    m.contrast = rng.uniform(0.7, 0.95);
  }
  m.base = rng.uniform(0.45, 0.65);
  m.detail = rng.uniform(0.1, 0.18);
  m.detail_scale = 0.03;
  m.tint = tintAround(rng, {0.9, 0.9, 0.9}, 0.15);
  return m;
}

Material randomClutter(Random& rng) {
  Material m;
  m.seed = rng.next();
  const double pick = rng.uniform();
  if (pick < 0.4) {
    m.kind = TextureKind::kBlobs;
    m.scale = rng.uniform(0.1, 0.3);
    m.contrast = 1.0;
  } else if (pick < 0.7) {
    m.kind = TextureKind::kTiles;
    m.scale = rng.uniform(0.1, 0.3);
    m.contrast = rng.uniform(0.6, 0.9);
  } else {
    m.kind = TextureKind::kNoise;
    m.scale = rng.uniform(0.3, 1.0);
    m.contrast = rng.uniform(0.7, 1.0);
  }
  m.base = rng.uniform(0.25, 0.75);
  m.detail = 0.1;
  m.detail_scale = 0.02;
  m.tint = tintAround(rng, {0.8, 0.8, 0.8}, 0.35);
  return m;
}

Material randomFoliage(Random& rng) {
  Material m;
  m.seed = rng.next();
  m.kind = TextureKind::kBlobs;
  m.scale = rng.uniform(0.15, 0.3);
  m.base = rng.uniform(0.3, 0.4);
  m.contrast = 0.8;
  m.detail = 0.15;
  m.detail_scale = 0.03;
  m.tint = tintAround(rng, {0.5, 0.9, 0.45}, 0.1);
  return m;
}

}  // namespace ssf::simulator
