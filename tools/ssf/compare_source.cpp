// The experiment `ssf compare` runs (see compare_source.h).
#include "compare_source.h"

#include <fstream>

#include "ssf/datasets/atomic_output.h"
#include "ssf/experiment/experiment_yaml.h"
#include "ssf/pipeline/estimator_registry.h"

namespace ssf::cli {

experiment::Experiment loadComparedExperiment(const std::string& file) {
  return file.empty() ? experiment::parseExperiment(embeddedDefaultExperimentYaml(), "embedded default experiment",
                                                    std::filesystem::current_path(), estimatorNames())
                      : experiment::loadExperiment(file, estimatorNames());
}

void saveExperimentText(const std::string& file, const std::filesystem::path& out) {
  writeFileAtomically(out / "experiment.yaml", [&](std::ostream& s) {
    if (file.empty()) {
      s << embeddedDefaultExperimentYaml();
    } else {
      s << std::ifstream(file).rdbuf();
    }
  });
}

}  // namespace ssf::cli
