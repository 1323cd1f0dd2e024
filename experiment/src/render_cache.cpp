// Render-once into the cache and cleanup after killed renders (render_cache.h,
// removeStaleRenders in datasets.h).
#include "render_cache.h"

#include <cerrno>
#include <csignal>
#include <fstream>
#include <string>
#include <system_error>
#include <unistd.h>
#include <vector>

#include "ssf/core/input_error.h"
#include "ssf/experiment/datasets.h"

namespace ssf::experiment {
namespace {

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

}  // namespace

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

}  // namespace ssf::experiment
