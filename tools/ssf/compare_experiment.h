#pragma once
// An experiment for `ssf compare`: which datasets, under which conditions, with
// which estimators and seeds, scored how. Parsed from YAML in one place
// (config/experiments/README.md documents the keys; default.yaml is embedded in the
// binary) with range checks; errors name file, line and key.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ssf/pipeline/estimator_registry.h"
#include "ssf/degradations/degradation_config.h"
#include "ssf/evaluation/evaluate.h"

namespace ssf::cli {

struct DatasetSpec {
  enum class Kind {
    kSimulated,  ///< generated from profile + seed + duration + resolution, cached in the out dir
    kFolder,     ///< an existing EuRoC ASL or KITTI raw folder
    kRealMotion, ///< images rendered along a real EuRoC flight or KITTI drive (`ssf simulate --trajectory`), cached
  };
  std::string name;                ///< unique; rows and figure names use it
  Kind kind = Kind::kSimulated;
  std::string profile;             ///< car | mav | handheld for simulated; a grouping label for folders
  std::uint64_t seed = 1;          ///< simulated: world, motion and noise
  double duration_s = 20.0;        ///< [s] simulated, >= 0.5
  int width = 256;                 ///< [px] simulated image width
  int height = 128;                ///< [px] simulated image height
  std::filesystem::path simulator_config;  ///< simulated: profile YAML; empty = built-in profile values
  std::filesystem::path path;      ///< folder datasets
  std::filesystem::path trajectory;  ///< real motion: EuRoC ASL folder or KITTI poses file
  std::filesystem::path times;       ///< real motion: KITTI times file (with a poses file)
  std::size_t max_frames = 0;        ///< real motion: render the first N frames only (0 = all)
  bool resolution_given = false;     ///< real motion: pass width x height (else the renderer's default)
  bool optional = false;           ///< folder / real motion: skip with a note when the input is absent
};

struct ConditionSpec {
  std::string name;                              ///< "normal", "vision", "all", a kind name, or any label
  std::optional<DegradationConfig> degradation;  ///< nullopt = clean; its seed is replaced per run
  std::string description;                       ///< one line for the report
  std::vector<std::string> datasets;             ///< dataset names it runs on; empty = every dataset
  std::vector<std::string> profiles;             ///< or: the profiles it runs on; empty = every profile
  std::string sweep;              ///< non-empty: a point of this intensity sweep (`sweeps:` key)
  double intensity = 0.0;         ///< the sweep's x value (event rate 0..1)
  std::string intensity_label;    ///< e.g. "event rate of occlusion"
};

struct EstimatorSpec {
  std::string label;          ///< shown in tables (defaults to the name)
  EstimatorRequest request;   ///< name + config/model files
  std::string unavailable;    ///< non-empty: not registered in this build; every run is Fail with this reason
};

struct SkippedEstimator {
  std::string name;
  std::string reason;
};

struct FailureCriteria {
  double min_pose_coverage = 0.9;      ///< [0, 1] fewer frames with a pose than this fraction: Fail
  double max_ate_over_path = 0.5;      ///< [-] ATE RMSE above this fraction of the path length: Fail (diverged)
  /// [1/min] more re-initializations than this per minute of sequence (one is always
  /// allowed in a shorter one): Fail; fewer but any: the run is "degraded", marked in
  /// every table and listed with the estimator's reasons.
  double max_resets_per_minute = 1.0;
};

/// "re-initialized 3 times in 20.0 s (more than 1 per minute)" when `resets` over a
/// sequence of `span_s` seconds break `failure`'s rule (at most max_resets_per_minute per
/// minute, one always allowed in a shorter sequence), else "".
std::string resetFailure(std::size_t resets, double span_s, const FailureCriteria& failure);

struct Experiment {
  std::string name = "experiment";
  std::string description;
  std::string source;                  ///< file it was read from ("embedded default" for the built-in one)
  std::vector<DatasetSpec> datasets;
  std::vector<ConditionSpec> conditions;
  std::vector<EstimatorSpec> estimators;
  std::vector<SkippedEstimator> skipped_estimators;  ///< listed but not registered in this build
  std::vector<std::uint64_t> seeds = {1};            ///< degradation seeds; one run per seed
  bool initialize_from_ground_truth = true;          ///< benchmarking start (flagged in the report)
  std::string initialization = "static";             ///< otherwise: static | dynamic | auto (EstimatorRequest)
  evaluation::EvaluationOptions evaluation;          ///< alignment, KITTI lengths, RPE deltas
  std::string alignment_name = "posyaw";
  FailureCriteria failure;
};

/// Reads an experiment YAML. Relative paths inside (datasets, config and model
/// files) are taken relative to the file's folder. `registered` lists the estimator
/// names this build has (estimatorNames()); others are skipped or kept as Fail rows
/// as the experiment's `unregistered_estimators` says. Throws InputError with file,
/// line and key.
Experiment loadExperiment(const std::filesystem::path& path, const std::vector<std::string>& registered);
/// Same from text; `source_name` names it in errors, `base_dir` resolves relative paths.
Experiment parseExperiment(const std::string& yaml_text, const std::string& source_name,
                           const std::filesystem::path& base_dir, const std::vector<std::string>& registered);

/// The default experiment compiled into the binary (config/experiments/default.yaml).
const std::string& embeddedDefaultExperimentYaml();

/// The degradation config of a condition name: "normal" -> nullopt, "vision"/"all" ->
/// presets, a kind name ("occlusion", ...) -> that kind alone at `probability`.
/// Throws InputError (file `source_name`) for anything else.
std::optional<DegradationConfig> conditionDegradation(const std::string& name, double probability,
                                                      const std::string& source_name);

}  // namespace ssf::cli
