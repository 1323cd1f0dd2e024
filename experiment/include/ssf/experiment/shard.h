#pragma once
// `ssf compare --shard K/N`: the grid's distinct runs dealt round-robin over N jobs of a
// cluster's job array, all writing into one shared cache; `--report-only` then writes
// the report from the complete cache. No scheduler of our own.
#include <cstddef>
#include <string>

namespace ssf::experiment {

struct Shard {
  std::size_t index = 1;  ///< K, 1-based
  std::size_t count = 1;  ///< N
};

/// "K/N" with 1 <= K <= N <= 100000; throws InputError naming `--shard` otherwise.
Shard parseShard(const std::string& text);

/// Whether the distinct run number `ordinal` (0-based, in plan order) is this shard's.
inline bool inShard(std::size_t ordinal, const Shard& shard) { return ordinal % shard.count == shard.index - 1; }

}  // namespace ssf::experiment
