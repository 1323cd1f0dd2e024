#pragma once
// Which experiment `ssf compare` runs: the YAML file given, or the embedded default
// (config/experiments/default.yaml, compiled into the binary by tools/CMakeLists.txt
// with embed_text.cmake).
#include <filesystem>
#include <string>

#include "ssf/experiment/experiment.h"

namespace ssf::cli {

const std::string& embeddedDefaultExperimentYaml();

/// Reads `file` (empty: the embedded default) for the estimators this build registers.
experiment::Experiment loadComparedExperiment(const std::string& file);

/// Writes the experiment text that is run to <out>/experiment.yaml (atomically).
void saveExperimentText(const std::string& file, const std::filesystem::path& out);

}  // namespace ssf::cli
