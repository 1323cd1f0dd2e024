#pragma once
// Running the ssf binary from a CLI test (targets define SSF_CLI_PATH).
#include <sys/wait.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

namespace ssf::test {

struct CommandResult {
  int exit_code = -1;
  std::string output;  ///< stdout (and stderr unless left out)
  double seconds = 0.0;
};

/// The ssf binary with `arguments` (already quoted where needed); with `timeout_s` > 0 it
/// is stopped after that many seconds, so a command that never returns fails.
inline CommandResult runSsf(const std::string& arguments, bool with_stderr = true, int timeout_s = 0) {
  const std::string prefix = timeout_s > 0 ? "timeout " + std::to_string(timeout_s) + " " : "";
  const std::string command =
      prefix + "'" + SSF_CLI_PATH + "' " + arguments + (with_stderr ? " 2>&1" : " 2>/dev/null");
  CommandResult result;
  const auto start = std::chrono::steady_clock::now();
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return result;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) result.output.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

inline std::string quoted(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

}  // namespace ssf::test
