#pragma once
// The run pipeline `ssf run` and `ssf compare` share: a read dataset, optionally
// degraded on the fly (no image copies), ground truth on the IMU clock for
// ground-truth initialization, an estimator from the factory, the runner, and the
// diagnostics JSON of the run. Nothing here prints except the estimator registry
// when asked to (EstimatorRequest::log), so parallel callers stay quiet.
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ssf/datasets/sequence.h"
#include "ssf/degradations/degradation_config.h"
#include "ssf/degradations/labels.h"
#include "ssf/estimator/runner.h"
#include "ssf/pipeline/estimator_registry.h"

namespace ssf::experiment {

struct PipelineRequest {
  EstimatorRequest estimator;
  std::optional<DegradationConfig> degradation;  ///< nullopt = the clean sequence
  bool initialize_from_ground_truth = false;     ///< benchmarking shortcut (flagged in diagnostics)
  /// `ssf run --measurements FILE`: refused before the run when the estimator has no
  /// learned measurements to record; empty = not asked for.
  std::string measurements_output;
  /// Called after each frame (done, total); may be empty.
  std::function<void(std::size_t, std::size_t)> progress;
};

struct PipelineResult {
  RunResult run;
  BuiltEstimator bundle;            ///< kept for add_diagnostics / measurement_rows after the run
  std::vector<FrameLabel> labels;   ///< per clean cam0 frame; empty without degradation
  std::size_t frames_textureless = 0;  ///< loaded frames with no usable texture (texture_check.h)
};

/// Checks the sequence (camera, IMU, ground truth when asked for), degrades it when
/// requested, builds the estimator and runs it. Throws InputError for bad input and
/// whatever the estimator throws.
PipelineResult runPipeline(const Sequence& sequence, const PipelineRequest& request);

/// What the diagnostics JSON says about the degradation, e.g. "preset all".
struct DiagnosticsSources {
  std::string dataset;             ///< path as given
  std::string degradation_source;  ///< "preset all", a file name, ...; ignored without degradation
};

/// The diagnostics JSON `ssf run --diagnostics` writes (timings, failures, counters,
/// estimator-specific fields).
nlohmann::json runDiagnosticsJson(const PipelineRequest& request, const DiagnosticsSources& sources,
                                  const Sequence& sequence, const PipelineResult& result);

}  // namespace ssf::experiment
