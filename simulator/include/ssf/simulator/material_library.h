#pragma once
// Random materials of a few families (facades, pavements, floors, walls, clutter), so
// every world's look is drawn from its seed.
#include "ssf/simulator/random.h"
#include "ssf/simulator/texture.h"

namespace ssf::simulator {

Material randomFacade(Random& rng);    ///< bricks, windows or plaster, warm or grey
Material randomPavement(Random& rng);  ///< asphalt-like multi-scale noise
Material randomFloor(Random& rng);     ///< tiles or noisy concrete
Material randomWall(Random& rng);      ///< indoor wall: plaster noise, bricks or blobs
Material randomClutter(Random& rng);   ///< high-contrast blobs, tiles or noise for objects
Material randomFoliage(Random& rng);   ///< dark green blobs for trees

}  // namespace ssf::simulator
