#pragma once
// RobustLossOptions -> a Ceres loss (null for kNone), owned by the caller.
#include <memory>

#include <ceres/loss_function.h>

#include "ssf/estimator/optimizer/sliding_window_options.h"

namespace ssf::optimizer {

std::unique_ptr<ceres::LossFunction> makeLossFunction(const RobustLossOptions& options);

}  // namespace ssf::optimizer
