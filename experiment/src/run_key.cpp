// Run cache keys (see run_key.h).
#include "ssf/experiment/run_key.h"

#include <filesystem>
#include <system_error>

#include "ssf/experiment/stable_hash.h"

namespace ssf::experiment {

std::string buildIdentity() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return "unknown build";
  const auto size = std::filesystem::file_size(exe, ec);
  const auto mtime = std::filesystem::last_write_time(exe, ec).time_since_epoch().count();
  return exe.string() + " " + std::to_string(size) + " " + std::to_string(mtime);
}

std::string runKey(const Experiment& experiment, const PreparedDataset& dataset, const RunSpec& run,
                   const std::string& build_identity) {
  const EstimatorRequest& request = experiment.estimators[run.estimator].request;
  StableHash hash;
  hash.add("run-v1").add(build_identity).add(dataset.key);
  hash.add(run.degradation ? toYaml(*run.degradation) : "clean");
  hash.add(request.name);
  // The shipped weights count by content too: retrained models must not reuse old runs.
  const std::string model = request.model.empty() ? defaultModelFile(request.name) : request.model;
  for (const std::string* file : {&model, &request.estimator_config, &request.frontend_config}) {
    if (file->empty()) {
      hash.add("<default>");
    } else {
      hash.addFileContents(*file);
    }
  }
  // "init <start>" whatever the other starts: a scalar experiment's keys stay as they were.
  hash.add("init " + experiment.starts[run.start]);
  return hash.hex();
}

}  // namespace ssf::experiment
