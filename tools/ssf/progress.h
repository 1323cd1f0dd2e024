#pragma once
// Progress line with rate and ETA on stderr for long CLI work. Libraries report
// through callbacks (done, total); only the CLI prints.
#include <chrono>
#include <cstddef>
#include <string>

namespace ssf::cli {

class ProgressPrinter {
 public:
  explicit ProgressPrinter(std::string label);
  /// Prints at most ~4 times a second, and always for the last item.
  void update(std::size_t done, std::size_t total);

 private:
  std::string label_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_print_;
};

}  // namespace ssf::cli
