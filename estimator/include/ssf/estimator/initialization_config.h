#pragma once
// The YAML declarations of the settings every estimator that starts itself shares (the
// static and dynamic initializers, the zero-velocity update), so the MSCKF's and the
// sliding window's sections spell, range and print them the same way.
#include <string>

#include "ssf/core/config_reader.h"
#include "ssf/estimator/dynamic_initializer.h"
#include "ssf/estimator/static_initializer.h"
#include "ssf/estimator/zero_velocity_detector.h"

namespace ssf {

/// Adds `<section>.<key>` fields bound to `options`.
void declareStaticInit(config::Schema& schema, const std::string& section, StaticInitOptions& options);
void declareDynamicInit(config::Schema& schema, const std::string& section, DynamicInitOptions& options);
void declareZeroVelocity(config::Schema& schema, const std::string& section, ZeroVelocityOptions& options);

}  // namespace ssf
