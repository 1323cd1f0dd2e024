// The registry of estimators by name (see estimator_registry.h).
#include "ssf/pipeline/estimator_registry.h"

#include <algorithm>
#include <stdexcept>

#include "builtin_estimators.h"
#include "ssf/core/input_error.h"

namespace ssf {

void EstimatorRegistry::add(const std::string& name, EstimatorMaker maker) {
  if (name.empty()) throw std::invalid_argument("an estimator needs a name");
  if (has(name)) throw std::invalid_argument("estimator '" + name + "' is already registered");
  if (!maker) throw std::invalid_argument("estimator '" + name + "' needs a maker");
  makers_.emplace_back(name, std::move(maker));
}

bool EstimatorRegistry::has(const std::string& name) const {
  return std::any_of(makers_.begin(), makers_.end(), [&](const auto& entry) { return entry.first == name; });
}

std::vector<std::string> EstimatorRegistry::names() const {
  std::vector<std::string> names;
  for (const auto& entry : makers_) names.push_back(entry.first);
  return names;
}

BuiltEstimator EstimatorRegistry::make(const EstimatorRequest& request, const RigCalibration& rig) const {
  for (const auto& [name, maker] : makers_) {
    if (name == request.name) return maker(request, rig);
  }
  std::string known;
  for (const auto& entry : makers_) known += (known.empty() ? "" : ", ") + entry.first;
  throw InputError("", 0, "estimator", "unknown estimator '" + request.name + "' (this build has: " + known + ")");
}

EstimatorRegistry& estimatorRegistry() {
  static EstimatorRegistry registry = [] {
    EstimatorRegistry built_in;
    pipeline_detail::registerClassicalEstimators(built_in);
#ifdef SSF_PIPELINE_WITH_LEARNED
    pipeline_detail::registerLearnedEstimators(built_in);
#endif
    return built_in;
  }();
  return registry;
}

BuiltEstimator makeEstimator(const EstimatorRequest& request, const RigCalibration& rig) {
  return estimatorRegistry().make(request, rig);
}

std::vector<std::string> estimatorNames() { return estimatorRegistry().names(); }

const std::vector<std::string>& everyBuiltInEstimatorName() {
  static const std::vector<std::string> names = {
      "msckf",         "imu-dead-reckoning", "optimizer-classical", "hybrid-replay", "hybrid-direct",
      "hybrid-soft",   "hybrid-hard",        "optimizer-full",      "neural-vo",     "neural-direct",
      "neural-soft",   "neural-hard",        "msckf-learned"};
  return names;
}

bool isBuiltInEstimatorName(const std::string& name) {
  const std::vector<std::string>& names = everyBuiltInEstimatorName();
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::string defaultModelFile(const std::string& estimator_name) {
#ifdef SSF_PIPELINE_WITH_LEARNED
  for (const char* variant : {"vo", "direct", "soft", "hard"}) {
    if (estimator_name == std::string("neural-") + variant || estimator_name == std::string("hybrid-") + variant) {
      return pipeline_detail::shippedModelPath(variant).string();
    }
  }
  if (estimator_name == "optimizer-full" || estimator_name == "msckf-learned") {
    return pipeline_detail::shippedModelPath("soft").string();
  }
#else
  (void)estimator_name;
#endif
  return "";
}

}  // namespace ssf
