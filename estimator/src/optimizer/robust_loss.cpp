#include "ssf/estimator/optimizer/robust_loss.h"

namespace ssf::optimizer {

std::unique_ptr<ceres::LossFunction> makeLossFunction(const RobustLossOptions& options) {
  switch (options.kind) {
    case RobustLossKind::kHuber: return std::make_unique<ceres::HuberLoss>(options.scale);
    case RobustLossKind::kCauchy: return std::make_unique<ceres::CauchyLoss>(options.scale);
    case RobustLossKind::kNone: break;
  }
  return nullptr;
}

}  // namespace ssf::optimizer
