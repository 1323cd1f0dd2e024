#pragma once
// Learning rate per optimizer step. The constant rate of the first recipes left the
// validation error jumping by 2x from epoch to epoch while the training loss was still
// falling (learned/models/README.md): a cosine decay to a small final rate lets the
// last epochs settle instead of hopping between minima.
#include <cstddef>

#include "ssf/learned/network_config.h"

namespace ssf::learned {

/// Rate for step `step` of `total_steps` (all epochs of the run, so a resumed run gets
/// what the uninterrupted one would). "constant": learning_rate throughout. "cosine":
/// learning_rate at step 0, learning_rate_final at the last step, half-cosine between.
double learningRateAt(const TrainingConfig& training, std::size_t step, std::size_t total_steps);

}  // namespace ssf::learned
