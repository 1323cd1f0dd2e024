#pragma once
// The built-in estimators, registered when the process-wide registry is first used.
#include <filesystem>
#include <string>

#include "ssf/pipeline/estimator_registry.h"

namespace ssf::pipeline_detail {

/// msckf, imu-dead-reckoning, optimizer-classical, hybrid-replay (classical_estimators.cpp).
void registerClassicalEstimators(EstimatorRegistry& registry);

#ifdef SSF_PIPELINE_WITH_LEARNED
/// neural-*, hybrid-*, optimizer-full, msckf-learned (learned_estimators.cpp, libtorch builds).
void registerLearnedEstimators(EstimatorRegistry& registry);

/// Shipped weights <variant>.pt: $SSF_MODEL_DIR, else the source tree this library was
/// built from, else the configured install prefix, else <exe>/../share/ssf/models.
std::filesystem::path shippedModelPath(const std::string& variant);
#endif

}  // namespace ssf::pipeline_detail
