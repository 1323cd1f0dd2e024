#pragma once
// Builds any estimator by name for a dataset, so `ssf run` and `ssf compare` create
// estimators the same way. Each estimator family adds its names and a branch in
// estimator_factory.cpp; nothing else in tools/ needs to know it exists.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ssf/datasets/sequence.h"
#include "ssf/estimator/estimator.h"

namespace ssf::cli {

struct EstimatorRequest {
  std::string name;              ///< one of estimatorNames()
  std::string frontend_config;   ///< feature tracker YAML; empty = built-in defaults
  std::string model;             ///< learned model file; empty = the shipped default for the name
  std::string estimator_config;  ///< estimator YAML (optimizer, MSCKF options); empty = defaults
  std::string replay_measurements;  ///< hybrid-replay: recorded learned measurements CSV (`ssf run --measurements`)
  std::string device = "cpu";    ///< learned estimators: where the network runs (cpu | cuda)
  bool verbose = true;           ///< print effective configs to stdout
};

struct EstimatorBundle {
  std::unique_ptr<Estimator> estimator;
  /// Adds estimator-specific fields (front-end statistics, per-frame masks ...) to
  /// the diagnostics JSON after the run; may be empty.
  std::function<void(nlohmann::json&)> add_diagnostics;
  /// Per-frame learned measurements as CSV rows (header first); empty when the
  /// estimator has no learned front end.
  std::function<std::vector<std::string>()> measurement_rows;
};

/// Every name makeEstimator() accepts, in the order help texts list them.
const std::vector<std::string>& estimatorNames();

/// The shipped model file an estimator loads when no --model is given (neural-*,
/// hybrid-*, optimizer-full, msckf-learned); empty for the others and without torch.
std::string defaultModelFile(const std::string& estimator_name);

/// Throws InputError for an unknown name or a bad config/model file.
EstimatorBundle makeEstimator(const EstimatorRequest& request, const Sequence& sequence);

}  // namespace ssf::cli
