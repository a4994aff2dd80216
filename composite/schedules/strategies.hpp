// Internal to composite/: the schedule generators, one per file in this folder, all with the same
// signature, in the way IceT keeps one compositing strategy per file under src/strategies/.
// make_schedule (schedule.cpp) validates ranks and rank before calling any of them, so a
// generator may assume ranks >= 1 and 0 <= rank < ranks. Every generator gives all ranks the same
// number of rounds (a rank with nothing to do in a round gets an empty one), so "round i" means
// the same step on every rank.
#pragma once

#include <cstdint>

#include "composite/schedule.hpp"

namespace vki::composite::schedules {

// One round: the image is cut into P row blocks; every rank sends block j to rank j.
Schedule direct_send(int ranks, int rank, uint32_t height, const StrategyOptions& options);

// Full images reduced pairwise up a binomial tree to rank 0.
Schedule binary_tree(int ranks, int rank, uint32_t height, const StrategyOptions& options);

// Fold to the largest power of two, then log2 rounds of pairwise half-image exchanges.
Schedule binary_swap(int ranks, int rank, uint32_t height, const StrategyOptions& options);

// Rounds of direct send inside groups of k_i ranks; options.radix, or automatic_radix(ranks).
// Throws UsageError for factors < 2 or factors whose product is not `ranks`.
Schedule radix_k(int ranks, int rank, uint32_t height, const StrategyOptions& options);

}  // namespace vki::composite::schedules
