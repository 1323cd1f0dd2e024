// `--shard K/N` (see shard.h).
#include "ssf/experiment/shard.h"

#include <cstdio>

#include "ssf/core/input_error.h"

namespace ssf::experiment {

Shard parseShard(const std::string& text) {
  unsigned long k = 0, n = 0;
  char slash = 0, extra = 0;
  const bool parsed = std::sscanf(text.c_str(), "%lu%c%lu%c", &k, &slash, &n, &extra) == 3 && slash == '/' &&
                      text.find_first_not_of("0123456789/") == std::string::npos;
  if (!parsed || k < 1 || n < 1 || k > n || n > 100000) {
    throw InputError("command line", 0, "--shard", "must be K/N with 1 <= K <= N <= 100000, got '" + text + "'");
  }
  return {static_cast<std::size_t>(k), static_cast<std::size_t>(n)};
}

}  // namespace ssf::experiment
