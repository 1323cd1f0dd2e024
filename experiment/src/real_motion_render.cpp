// `ssf simulate --trajectory` as a child process (see real_motion_render.h).
#include "real_motion_render.h"

#include <stdexcept>
#include <string>
#include <sys/wait.h>
#include <system_error>
#include <unistd.h>
#include <vector>

#include "ssf/core/input_error.h"

namespace ssf::experiment {
namespace {

std::filesystem::path executableOrSelf(const std::filesystem::path& ssf_executable, const DatasetSpec& spec) {
  if (!ssf_executable.empty()) return ssf_executable;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find the ssf executable to render " + spec.name);
  return exe;
}

}  // namespace

void renderRealMotion(const DatasetSpec& spec, const std::filesystem::path& out,
                      const std::filesystem::path& ssf_executable) {
  const std::filesystem::path exe = executableOrSelf(ssf_executable, spec);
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

}  // namespace ssf::experiment
