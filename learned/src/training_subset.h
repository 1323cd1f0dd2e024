#pragma once
// Seeded subsets of the training subsequences (torch-free): the learning curves
// (learned/learning_curve.sh) train on growing subsets of one data set.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace ssf::learned {

/// starts[s] lists the first frames of sequence s's subsequences of `length` pairs. Keeps
/// ceil(max_pairs / length) of them, a prefix of one seeded shuffle of every (sequence,
/// start): the subset is drawn evenly from all sequences, and for one seed a smaller
/// subset is contained in a larger one. Each list stays sorted. Keeps all when they hold
/// fewer pairs than max_pairs.
void keepRandomSubset(std::vector<std::vector<std::size_t>>& starts, std::size_t max_pairs, int length,
                      std::uint64_t seed);

}  // namespace ssf::learned
