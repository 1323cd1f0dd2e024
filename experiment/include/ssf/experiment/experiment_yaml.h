#pragma once
// Reads an experiment (experiment.h) from YAML in one place, with range checks;
// errors name file, line and key (config/experiments/README.md documents the keys).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ssf/degradations/degradation_config.h"
#include "ssf/experiment/experiment.h"

namespace ssf::experiment {

/// Reads an experiment YAML. Relative paths inside (datasets, config and model
/// files) are taken relative to the file's folder. `registered` lists the estimator
/// names this build has (estimatorNames()); others are skipped or kept as Fail rows
/// as the experiment's `unregistered_estimators` says. Throws InputError with file,
/// line and key.
Experiment loadExperiment(const std::filesystem::path& path, const std::vector<std::string>& registered);
/// Same from text; `source_name` names it in errors, `base_dir` resolves relative paths.
Experiment parseExperiment(const std::string& yaml_text, const std::string& source_name,
                           const std::filesystem::path& base_dir, const std::vector<std::string>& registered);

/// The degradation config of a condition name: "normal" -> nullopt, "vision"/"all" ->
/// presets, a kind name ("occlusion", ...) -> that kind alone at `probability`.
/// Throws InputError (file `source_name`) for anything else.
std::optional<DegradationConfig> conditionDegradation(const std::string& name, double probability,
                                                      const std::string& source_name);

}  // namespace ssf::experiment
