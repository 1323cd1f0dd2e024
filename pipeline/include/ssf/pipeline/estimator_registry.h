#pragma once
// Every estimator by name, for any program that links ssf::pipeline: `ssf run`,
// `ssf compare`, the benchmarks and the examples build estimators the same way.
//
//   ssf::EstimatorRequest request;
//   request.name = "hybrid-soft";                  // estimatorNames() lists this build's
//   request.estimator_config = "my_settings.yaml"; // optional: msckf / sliding_window sections
//   ssf::BuiltEstimator built = ssf::makeEstimator(request, ssf::rigCalibration(sequence));
//
// The registry starts with the built-in estimators: the classical ones always, the
// learned and hybrid ones in a libtorch build (they come from ssf::learned, which this
// target links then). A program adds its own with estimatorRegistry().add(), before
// building estimators from several threads (making is safe to call concurrently).
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "ssf/estimator/calibration.h"
#include "ssf/estimator/estimator.h"

namespace ssf {

struct EstimatorRequest {
  std::string name;              ///< one of estimatorNames()
  std::string frontend_config;   ///< feature tracker YAML; empty = built-in defaults
  std::string model;             ///< learned model file; empty = the shipped default for the name
  std::string estimator_config;  ///< estimator YAML (`msckf`, `sliding_window` sections); empty = defaults
  std::string replay_measurements;  ///< hybrid-replay: recorded learned measurements CSV (`ssf run --measurements`)
  std::string device = "cpu";    ///< learned estimators: where the network runs (cpu | cuda)
  /// How an estimator starts itself (when not given a known state): static | dynamic |
  /// auto (static at rest, else dynamic); empty = its config's. Those with KLT tracks
  /// (msckf, msckf-learned, optimizer-classical, optimizer-full) have a dynamic start;
  /// asking the others for `dynamic` is an error, `auto` lets them wait for rest.
  std::string initialization;
  std::ostream* log = nullptr;   ///< where the effective configs are printed; nullptr = quiet
};

struct BuiltEstimator {
  std::unique_ptr<Estimator> estimator;
  /// Adds estimator-specific fields (front-end statistics, learned measurements ...) to
  /// the diagnostics JSON after the run; may be empty.
  std::function<void(nlohmann::json&)> add_diagnostics;
  /// Per-frame learned measurements as CSV rows (header first); empty when the
  /// estimator has no learned front end.
  std::function<std::vector<std::string>()> measurement_rows;
};

/// Builds one estimator; throws InputError for a bad config or model file.
using EstimatorMaker = std::function<BuiltEstimator(const EstimatorRequest&, const RigCalibration&)>;

class EstimatorRegistry {
 public:
  /// Throws std::invalid_argument when `name` is empty or already taken.
  void add(const std::string& name, EstimatorMaker maker);
  bool has(const std::string& name) const;
  /// In registration order (the order help texts list them).
  std::vector<std::string> names() const;
  /// Throws InputError for an unknown name, naming the known ones.
  BuiltEstimator make(const EstimatorRequest& request, const RigCalibration& rig) const;

 private:
  std::vector<std::pair<std::string, EstimatorMaker>> makers_;
};

/// The process-wide registry, with the built-in estimators of this build.
EstimatorRegistry& estimatorRegistry();

/// estimatorRegistry().make(request, rig).
BuiltEstimator makeEstimator(const EstimatorRequest& request, const RigCalibration& rig);

/// estimatorRegistry().names().
std::vector<std::string> estimatorNames();

/// Every built-in name some build of ssf registers, with or without libtorch, so a
/// misspelt name ("mskcf") is told apart from one this build merely lacks.
const std::vector<std::string>& everyBuiltInEstimatorName();
bool isBuiltInEstimatorName(const std::string& name);

/// The shipped model file an estimator loads when the request names none (neural-*,
/// hybrid-*, optimizer-full, msckf-learned); empty for the others and without torch.
std::string defaultModelFile(const std::string& estimator_name);

}  // namespace ssf
