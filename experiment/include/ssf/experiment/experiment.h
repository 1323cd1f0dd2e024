#pragma once
// An experiment for `ssf compare`: which datasets, under which conditions, with
// which estimators and seeds, scored how. experiment_yaml.h reads it from YAML
// (config/experiments/README.md documents the keys).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ssf/degradations/degradation_config.h"
#include "ssf/evaluation/evaluate.h"
#include "ssf/experiment/fail_rules.h"
#include "ssf/pipeline/estimator_registry.h"

namespace ssf::experiment {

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

/// The benchmarking start: the ground-truth state at the first frame (no real start).
inline constexpr const char* kGroundTruthStart = "ground-truth";

struct Experiment {
  std::string name = "experiment";
  std::string description;
  std::string source;                  ///< file it was read from ("embedded default" for the built-in one)
  std::vector<DatasetSpec> datasets;
  std::vector<ConditionSpec> conditions;
  std::vector<EstimatorSpec> estimators;
  std::vector<SkippedEstimator> skipped_estimators;  ///< listed but not registered in this build
  std::vector<std::uint64_t> seeds = {1};            ///< degradation seeds; one run per seed
  /// How the estimators start, a grid dimension like the seeds: ground-truth (benchmarking,
  /// flagged in the report) or static | dynamic | auto (EstimatorRequest::initialization).
  std::vector<std::string> starts = {kGroundTruthStart};
  evaluation::EvaluationOptions evaluation;          ///< alignment, KITTI lengths, RPE deltas
  std::string alignment_name = "posyaw";
  FailureCriteria failure;
};

}  // namespace ssf::experiment
