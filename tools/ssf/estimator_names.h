#pragma once
// Every estimator name some build of ssf registers, with or without libtorch, so a
// misspelt name ("mskcf") is told apart from one this build merely lacks
// ("neural-soft" without libtorch). estimatorNames() (estimator_factory.h) is the
// subset this build has; a test checks it is a subset.
#include <algorithm>
#include <string>
#include <vector>

namespace ssf::cli {

inline const std::vector<std::string>& everyEstimatorName() {
  static const std::vector<std::string> names = {
      "msckf",         "imu-dead-reckoning", "optimizer-classical", "hybrid-replay", "hybrid-direct",
      "hybrid-soft",   "hybrid-hard",        "optimizer-full",      "neural-vo",     "neural-direct",
      "neural-soft",   "neural-hard",        "msckf-learned"};
  return names;
}

inline bool isEstimatorName(const std::string& name) {
  const std::vector<std::string>& names = everyEstimatorName();
  return std::find(names.begin(), names.end(), name) != names.end();
}

}  // namespace ssf::cli
