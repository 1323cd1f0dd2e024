#pragma once
// Frames with no usable texture (all black, all white, one constant grey: a dead
// or covered camera, a broken export). Estimators run over them without a word,
// so the run pipeline counts them and the tools warn about them.
#include "ssf/core/image.h"

namespace ssf::experiment {

/// Below this standard deviation of the grey levels [0..255] a frame has nothing to
/// track: sensor noise alone in a dark frame gives ~1-2, the faintest real scene more.
inline constexpr double kMinTextureStdDev = 2.0;

/// True when `image` is present and its grey levels (all channels) vary less than
/// kMinTextureStdDev.
bool lacksTexture(const Image& image);

}  // namespace ssf::experiment
