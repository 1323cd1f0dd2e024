#include "training_subset.h"

#include <algorithm>
#include <random>
#include <utility>

namespace ssf::learned {

void keepRandomSubset(std::vector<std::vector<std::size_t>>& starts, std::size_t max_pairs, int length,
                      std::uint64_t seed) {
  std::vector<std::pair<std::size_t, std::size_t>> all;
  for (std::size_t s = 0; s < starts.size(); ++s) {
    for (std::size_t k0 : starts[s]) all.emplace_back(s, k0);
  }
  // Its own stream: the draw must not depend on max_pairs, or subsets would not nest.
  std::mt19937_64 rng(seed * 6364136223846793005ull + 1442695040888963407ull);
  std::shuffle(all.begin(), all.end(), rng);
  const std::size_t per = static_cast<std::size_t>(std::max(1, length));
  const std::size_t keep = std::min(all.size(), (max_pairs + per - 1) / per);
  for (auto& s : starts) s.clear();
  for (std::size_t i = 0; i < keep; ++i) starts[all[i].first].push_back(all[i].second);
  for (auto& s : starts) std::sort(s.begin(), s.end());
}

}  // namespace ssf::learned
