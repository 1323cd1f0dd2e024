#pragma once
// Divergence detection for the MSCKF, run after propagation and after each update.
// A diverged filter is reported (FailureEvent) and re-initialized by the filter.
#include <optional>
#include <string>

#include "ssf/estimator/msckf_options.h"
#include "ssf/estimator/msckf_state.h"

namespace ssf {

/// Why the state is unusable, or nullopt when it is healthy. Checks, in order: finite
/// state and covariance, positive variances, positive semi-definiteness (LDLT of the
/// correlation matrix), standard deviations and speed/bias magnitudes against `limits`.
std::optional<std::string> checkFilterHealth(const MsckfState& state, const MsckfDivergenceOptions& limits);

}  // namespace ssf
