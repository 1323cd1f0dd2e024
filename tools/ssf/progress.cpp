#include "progress.h"

#include <cstdio>
#include <unistd.h>

namespace ssf::cli {

ProgressPrinter::ProgressPrinter(std::string label)
    : label_(std::move(label)), start_(std::chrono::steady_clock::now()), last_print_() {}

void ProgressPrinter::update(std::size_t done, std::size_t total) {
  const auto now = std::chrono::steady_clock::now();
  const bool finished = done >= total;
  if (!finished && now - last_print_ < std::chrono::milliseconds(250)) return;
  last_print_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0.0 ? static_cast<double>(done) / elapsed : 0.0;
  const double eta = rate > 0.0 ? static_cast<double>(total - done) / rate : 0.0;
  const double percent = total > 0 ? 100.0 * static_cast<double>(done) / static_cast<double>(total) : 100.0;
  // A carriage return keeps one line on a terminal; logs get one line per update.
  const char* end = finished ? "\n" : (isatty(fileno(stderr)) ? "\r" : "\n");
  std::fprintf(stderr, "%s: %zu/%zu (%5.1f%%) %.1f/s elapsed %.0fs ETA %.0fs%s", label_.c_str(), done, total,
               percent, rate, elapsed, eta, end);
  std::fflush(stderr);
}

}  // namespace ssf::cli
