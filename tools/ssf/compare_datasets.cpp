#include "compare_datasets.h"

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <fstream>
#include <stdexcept>
#include <sys/wait.h>
#include <unistd.h>
#include <system_error>
#include <utility>
#include <vector>

#include "compare_hash.h"
#include "ssf/datasets/dataset.h"
#include "ssf/estimator/input_error.h"
#include "ssf/simulator/simulation.h"
#include "ssf/simulator/simulation_config.h"

namespace ssf::cli {
namespace {

/// Folder identity without reading every image: sorted relative paths, sizes and
/// modification times of every file.
void addFolderListing(StableHash& hash, const std::filesystem::path& folder) {
  std::vector<std::string> entries;
  std::error_code ec;
  for (auto it = std::filesystem::recursive_directory_iterator(folder, ec);
       !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
    if (!it->is_regular_file(ec)) continue;
    const auto size = it->file_size(ec);
    const auto mtime = it->last_write_time(ec).time_since_epoch().count();
    entries.push_back(std::filesystem::relative(it->path(), folder, ec).string() + " " + std::to_string(size) + " " +
                      std::to_string(mtime));
  }
  std::sort(entries.begin(), entries.end());
  for (const std::string& e : entries) hash.add(e);
}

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

/// `ssf simulate --trajectory ...` as a child process of this very binary, so the
/// comparison renders real motions exactly as the command does (no shell involved).
void renderRealMotion(const DatasetSpec& spec, const std::filesystem::path& out) {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find the ssf executable to render " + spec.name);
  std::vector<std::string> args = {exe.string(), "simulate", "--trajectory", spec.trajectory.string(), "--out",
                                   out.string(), "--seed", std::to_string(spec.seed)};
  if (!spec.times.empty()) args.insert(args.end(), {"--times", spec.times.string()});
  if (spec.resolution_given) args.insert(args.end(), {"--resolution", std::to_string(spec.width) + "x" + std::to_string(spec.height)});
  if (spec.max_frames > 0) args.insert(args.end(), {"--max-frames", std::to_string(spec.max_frames)});
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed while rendering " + spec.name);
  if (pid == 0) {
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw InputError(spec.trajectory.string(), 0, "datasets." + spec.name,
                     "ssf simulate --trajectory failed (exit status " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
  }
}

std::string hostName() {
  char host[256] = "host";
  ::gethostname(host, sizeof(host) - 1);
  return host;
}

/// The pid in "<...>.partial-<host>-<pid>[...]" when `name` is a render of this host; 0 otherwise.
pid_t renderPid(const std::string& name, const std::string& host) {
  const std::string marker = ".partial-" + host + "-";
  const std::size_t at = name.find(marker);
  if (at == std::string::npos) return 0;
  pid_t pid = 0;
  for (std::size_t i = at + marker.size(); i < name.size() && name[i] >= '0' && name[i] <= '9'; ++i) {
    if (pid > 100'000'000) return 0;  // no real pid; leave the entry alone
    pid = 10 * pid + (name[i] - '0');
  }
  return pid;
}

/// A killed process not yet reaped (a zombie) answers kill(pid, 0) but is gone.
bool processAlive(pid_t pid) {
  if (::kill(pid, 0) != 0 && errno != EPERM) return false;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return true;  // no /proc: trust kill()
  const std::size_t end = line.rfind(')');      // "pid (comm) S ...", comm may hold spaces
  return end == std::string::npos || end + 2 >= line.size() || line[end + 2] != 'Z';
}

/// Renders `folder` unless it exists: into a temporary folder of this host and process,
/// then renamed into place, so an interrupted render is never taken for a cached dataset
/// and shards of a job array rendering the same dataset at once do not collide (the
/// first rename wins; the others drop their copy). True when this call rendered it.
bool renderOnce(const std::filesystem::path& folder, const std::function<void(const std::filesystem::path&)>& render) {
  if (std::filesystem::exists(folder)) return false;
  const std::filesystem::path partial = folder.string() + ".partial-" + hostName() + "-" + std::to_string(::getpid());
  std::filesystem::remove_all(partial);
  std::filesystem::create_directories(folder.parent_path());
  render(partial);
  std::error_code error;
  std::filesystem::rename(partial, folder, error);
  if (error) {
    std::filesystem::remove_all(partial);
    if (!std::filesystem::is_directory(folder)) {
      throw InputError(folder.string(), 0, "", "cannot move the rendered dataset into place: " + error.message());
    }
  }
  return true;
}

}  // namespace

std::string datasetKey(const DatasetSpec& spec) {
  StableHash hash;
  if (spec.kind == DatasetSpec::Kind::kSimulated) {
    hash.add("simulated-v1").add(spec.profile).add(std::to_string(spec.seed)).add(std::to_string(spec.duration_s));
    hash.add(std::to_string(spec.width) + "x" + std::to_string(spec.height));
    if (spec.simulator_config.empty()) {
      hash.add("built-in profile");
    } else {
      hash.addFileContents(spec.simulator_config);
    }
  } else if (spec.kind == DatasetSpec::Kind::kRealMotion) {
    hash.add("real-motion-v1").add(std::to_string(spec.seed)).add(std::to_string(spec.max_frames));
    hash.add(spec.resolution_given ? std::to_string(spec.width) + "x" + std::to_string(spec.height) : "default size");
    if (std::filesystem::is_directory(spec.trajectory)) {
      addFolderListing(hash, spec.trajectory);
    } else {
      hash.addFileContents(spec.trajectory);
    }
    if (!spec.times.empty()) hash.addFileContents(spec.times);
  } else {
    hash.add("folder-v1").add(std::filesystem::absolute(spec.path).lexically_normal().string());
    addFolderListing(hash, spec.path);
  }
  return hash.hex();
}

PreparedDataset prepareDataset(const DatasetSpec& spec, const std::filesystem::path& cache_dir,
                               const std::function<void(std::size_t, std::size_t)>& progress) {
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
    const bool present = std::filesystem::exists(spec.trajectory) && (spec.times.empty() || std::filesystem::exists(spec.times));
    if (!present) {
      const std::string what = std::filesystem::exists(spec.trajectory) ? spec.times.string() : spec.trajectory.string();
      if (!spec.optional) throw InputError(what, 0, "datasets." + spec.name, "real-motion input does not exist");
      prepared.skipped_reason = what + " is absent (optional dataset)";
      return prepared;
    }
    prepared.key = datasetKey(spec);
    prepared.folder = cache_dir / (spec.name + "-" + prepared.key);
    prepared.generated = renderOnce(prepared.folder, [&](const std::filesystem::path& partial) {
      renderRealMotion(spec, partial);
    });
  } else {
    prepared.key = datasetKey(spec);
    prepared.folder = cache_dir / (spec.name + "-" + prepared.key);
    prepared.generated = renderOnce(prepared.folder, [&](const std::filesystem::path& partial) {
      const simulator::Simulation simulation(simulationConfigOf(spec));
      simulator::writeSimulation(simulation, partial, progress);
    });
  }
  auto sequence = std::make_shared<Sequence>(readDataset(prepared.folder));
  if (sequence->cameras.empty()) throw InputError(prepared.folder.string(), 0, "", "dataset has no camera");
  if (sequence->ground_truth.empty()) {
    throw InputError(prepared.folder.string(), 0, "", "dataset has no ground truth: a comparison needs it");
  }
  prepared.sequence = std::move(sequence);
  return prepared;
}

std::vector<std::string> removeStaleRenders(const std::filesystem::path& cache_dir) {
  std::vector<std::string> removed;
  std::error_code ec;
  if (!std::filesystem::is_directory(cache_dir, ec)) return removed;
  const std::string host = hostName();
  std::vector<std::filesystem::path> stale;
  for (const auto& entry : std::filesystem::directory_iterator(cache_dir, ec)) {
    const pid_t pid = renderPid(entry.path().filename().string(), host);
    if (pid > 0 && pid != ::getpid() && !processAlive(pid)) stale.push_back(entry.path());
  }
  for (const std::filesystem::path& path : stale) {
    std::filesystem::remove_all(path, ec);
    if (!ec) removed.push_back(path.filename().string());
  }
  return removed;
}

Trajectory groundTruthTrajectory(const Sequence& sequence) {
  Trajectory trajectory;
  trajectory.reserve(sequence.ground_truth.size());
  for (const GroundTruthState& g : sequence.ground_truth) trajectory.push_back({g.t_ns, g.T_W_B});
  return trajectory;
}

}  // namespace ssf::cli
