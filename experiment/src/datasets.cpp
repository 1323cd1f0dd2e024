// Datasets made ready to run (see datasets.h).
#include "ssf/experiment/datasets.h"

#include <mutex>
#include <utility>

#include "parallel.h"
#include "real_motion_render.h"
#include "render_cache.h"
#include "ssf/datasets/dataset.h"
#include "ssf/core/input_error.h"
#include "ssf/experiment/dataset_key.h"
#include "ssf/simulator/simulation.h"
#include "ssf/simulator/simulation_config.h"

namespace ssf::experiment {
namespace {

simulator::SimulationConfig simulationConfigOf(const DatasetSpec& spec) {
  const auto profile = simulator::motionProfileFromString(spec.profile);
  if (!profile) throw InputError("experiment", 0, "datasets." + spec.name + ".profile", "unknown profile " + spec.profile);
  simulator::SimulationConfig config = spec.simulator_config.empty() ? simulator::defaultSimulationConfig(*profile)
                                                                     : simulator::loadSimulationConfig(spec.simulator_config);
  if (config.profile != *profile) {
    throw InputError(spec.simulator_config.string(), 0, "profile",
                     "is " + simulator::toString(config.profile) + " but the dataset asks for " + spec.profile);
  }
  config.seed = spec.seed;
  config.duration_s = spec.duration_s;
  config.camera.width = spec.width;
  config.camera.height = spec.height;
  return config;
}

/// Where a rendered dataset lives in the cache: <cache_dir>/<name>-<key>.
void placeInCache(const DatasetSpec& spec, const std::filesystem::path& cache_dir, PreparedDataset& prepared) {
  prepared.key = datasetKey(spec);
  prepared.folder = cache_dir / (spec.name + "-" + prepared.key);
}

/// False (with the reason set) when an optional real-motion input is absent.
bool realMotionPresent(const DatasetSpec& spec, PreparedDataset& prepared) {
  const bool present = std::filesystem::exists(spec.trajectory) && (spec.times.empty() || std::filesystem::exists(spec.times));
  if (present) return true;
  const std::string what = std::filesystem::exists(spec.trajectory) ? spec.times.string() : spec.trajectory.string();
  if (!spec.optional) throw InputError(what, 0, "datasets." + spec.name, "real-motion input does not exist");
  prepared.skipped_reason = what + " is absent (optional dataset)";
  return false;
}

/// Reads the prepared folder; a comparison needs a camera and ground truth.
void readPrepared(PreparedDataset& prepared) {
  auto sequence = std::make_shared<Sequence>(readDataset(prepared.folder));
  if (sequence->cameras.empty()) throw InputError(prepared.folder.string(), 0, "", "dataset has no camera");
  if (sequence->ground_truth.empty()) {
    throw InputError(prepared.folder.string(), 0, "", "dataset has no ground truth: a comparison needs it");
  }
  prepared.sequence = std::move(sequence);
}

}  // namespace

PreparedDataset prepareDataset(const DatasetSpec& spec, const std::filesystem::path& cache_dir,
                               const std::function<void(std::size_t, std::size_t)>& progress,
                               const std::filesystem::path& ssf_executable) {
  PreparedDataset prepared;
  if (spec.kind == DatasetSpec::Kind::kFolder) {
    if (!std::filesystem::exists(spec.path)) {
      if (!spec.optional) throw InputError(spec.path.string(), 0, "datasets." + spec.name, "dataset folder does not exist");
      prepared.skipped_reason = "folder " + spec.path.string() + " is absent (optional dataset)";
      return prepared;
    }
    prepared.folder = spec.path;
    prepared.key = datasetKey(spec);
  } else if (spec.kind == DatasetSpec::Kind::kRealMotion) {
    if (!realMotionPresent(spec, prepared)) return prepared;
    placeInCache(spec, cache_dir, prepared);
    prepared.generated = renderOnce(prepared.folder, [&](const std::filesystem::path& partial) {
      renderRealMotion(spec, partial, ssf_executable);
    });
  } else {
    placeInCache(spec, cache_dir, prepared);
    prepared.generated = renderOnce(prepared.folder, [&](const std::filesystem::path& partial) {
      const simulator::Simulation simulation(simulationConfigOf(spec));
      simulator::writeSimulation(simulation, partial, progress);
    });
  }
  readPrepared(prepared);
  return prepared;
}

std::vector<PreparedDataset> prepareDatasets(const Experiment& experiment, const std::filesystem::path& cache_dir,
                                             std::size_t jobs, const DatasetObserver& observer) {
  for (const std::string& name : removeStaleRenders(cache_dir)) {
    if (observer.removed_stale) observer.removed_stale(name);
  }
  std::vector<PreparedDataset> datasets(experiment.datasets.size());
  std::mutex mutex;  // the observer is called one at a time
  parallelFor(datasets.size(), jobs, [&](std::size_t i) {
    datasets[i] = prepareDataset(experiment.datasets[i], cache_dir, [&](std::size_t done, std::size_t total) {
      std::lock_guard<std::mutex> lock(mutex);
      if (observer.rendering) observer.rendering(i, done, total);
    });
    std::lock_guard<std::mutex> lock(mutex);
    if (observer.prepared) observer.prepared(i, datasets[i]);
  });
  return datasets;
}

Trajectory groundTruthTrajectory(const Sequence& sequence) {
  Trajectory trajectory;
  trajectory.reserve(sequence.ground_truth.size());
  for (const GroundTruthState& g : sequence.ground_truth) trajectory.push_back({g.t_ns, g.T_W_B});
  return trajectory;
}

}  // namespace ssf::experiment
