// The strategy-independent half of schedule.hpp: row splitting, argument checks and dispatch to
// the generators in schedules/, the gather round, and the command-line spellings. The automatic
// radix-k factorization lives here (not in radix_k.cpp) because "auto" and the CLI's reporting of
// the chosen factors use it too.
#include "composite/schedule.hpp"

#include <algorithm>
#include <cstdint>
#include <functional>
#include <string_view>

#include "composite/schedules/strategies.hpp"
#include "util/error.hpp"
#include "util/parse.hpp"

namespace vki::composite {

std::vector<Region> split_rows(Region region, uint32_t parts) {
  VKI_REQUIRE(parts >= 1, Error, "split_rows: parts must be at least 1");
  // An inverted region counts as empty: its parts are all empty, placed at row_begin.
  const uint32_t rows = region.empty() ? 0 : region.rows();
  const uint32_t base = rows / parts, extra = rows % parts;
  std::vector<Region> out;
  out.reserve(parts);
  uint32_t begin = region.row_begin;
  for (uint32_t i = 0; i < parts; ++i) {
    const uint32_t end = begin + base + (i < extra ? 1 : 0);
    out.push_back({begin, end});
    begin = end;
  }
  return out;
}

Schedule make_schedule(Strategy strategy, int ranks, int rank, uint32_t height,
                       const StrategyOptions& options) {
  VKI_REQUIRE(ranks >= 1, UsageError, "ranks must be at least 1, got " << ranks);
  VKI_REQUIRE(rank >= 0 && rank < ranks, UsageError,
              "rank " << rank << " is out of range for " << ranks << " ranks");
  switch (strategy) {
    case Strategy::DirectSend:
      return schedules::direct_send(ranks, rank, height, options);
    case Strategy::BinaryTree:
      return schedules::binary_tree(ranks, rank, height, options);
    case Strategy::BinarySwap:
      return schedules::binary_swap(ranks, rank, height, options);
    case Strategy::RadixK:
      return schedules::radix_k(ranks, rank, height, options);
    case Strategy::Auto:
      // Auto is radix-k with automatic factors; factors the user gave belong to radix-k only.
      return schedules::radix_k(ranks, rank, height, StrategyOptions{});
  }
  throw Error("make_schedule: unknown strategy");
}

Round gather_round(const std::vector<Region>& final_regions, int rank, int root) {
  const int ranks = static_cast<int>(final_regions.size());
  VKI_REQUIRE(rank >= 0 && rank < ranks, UsageError,
              "gather: rank " << rank << " is out of range for " << ranks << " ranks");
  VKI_REQUIRE(root >= 0 && root < ranks, UsageError,
              "gather: root " << root << " is out of range for " << ranks << " ranks");
  Round round;
  if (rank != root) {
    const Region& mine = final_regions[static_cast<size_t>(rank)];
    if (!mine.empty()) round.sends.push_back({root, mine});
    return round;
  }
  for (int peer = 0; peer < ranks; ++peer) {
    const Region& theirs = final_regions[static_cast<size_t>(peer)];
    if (peer != root && !theirs.empty()) {
      round.receives.push_back({peer, theirs, ReceiveMode::Copy});
    }
  }
  return round;
}

namespace {

struct StrategySpelling {
  Strategy strategy;
  const char* name;
};
constexpr StrategySpelling kSpellings[] = {
    {Strategy::DirectSend, "direct-send"},
    {Strategy::BinaryTree, "binary-tree"},
    {Strategy::BinarySwap, "binary-swap"},
    {Strategy::RadixK, "radix-k"},
    {Strategy::Auto, "auto"},
};

}  // namespace

Strategy parse_strategy(const std::string& text) {
  for (const StrategySpelling& s : kSpellings) {
    if (text == s.name) return s.strategy;
  }
  throw UsageError(
      "--strategy: expected direct-send, binary-tree, binary-swap, radix-k or auto, "
      "got '" +
      text + "'");
}

const char* strategy_name(Strategy strategy) {
  for (const StrategySpelling& s : kSpellings) {
    if (s.strategy == strategy) return s.name;
  }
  return "unknown";
}

std::vector<uint32_t> parse_radix(const std::string& text) {
  std::vector<uint32_t> factors;
  for (std::string_view part : split(text, ',')) {
    const uint64_t k = parse_u64(part, "--radix");
    VKI_REQUIRE(k >= 2, UsageError, "--radix: factors must be at least 2, got '" << text << "'");
    VKI_REQUIRE(k <= UINT32_MAX, UsageError, "--radix: factor '" << part << "' is too large");
    factors.push_back(static_cast<uint32_t>(k));
  }
  return factors;
}

// IceT's default target is k = 8: rounds of direct send among 8 ranks balance the number of
// messages per round (k - 1) against the number of rounds (log_k P). The rule, applied to the
// ranks not yet factored (R, starting at P):
//   - take the largest k in [2, 8] that divides R, so each factor is as close to 8 as it can be
//     without exceeding it;
//   - if none divides R (every prime factor of R is above 8), take R's smallest prime factor:
//     a prime round cannot be split further, so it is one round of direct send among p ranks.
// The factors are listed largest first. Examples: 1 -> {} (no rounds), 2..8 -> {P} (one round
// of direct send), 12 -> {6, 2}, 24 -> {8, 3}, 64 -> {8, 8}, 128 -> {8, 8, 2}, 22 -> {11, 2}.
std::vector<uint32_t> automatic_radix(int ranks) {
  VKI_REQUIRE(ranks >= 1, UsageError, "ranks must be at least 1, got " << ranks);
  std::vector<uint32_t> factors;
  uint32_t rest = static_cast<uint32_t>(ranks);
  while (rest > 1) {
    uint32_t k = 0;
    for (uint32_t candidate = 8; candidate >= 2 && k == 0; --candidate) {
      if (rest % candidate == 0) k = candidate;
    }
    if (k == 0) {
      k = rest;  // rest is prime unless a factor is found below
      for (uint32_t p = 11; static_cast<uint64_t>(p) * p <= rest; p += 2) {
        if (rest % p == 0) {
          k = p;
          break;
        }
      }
    }
    factors.push_back(k);
    rest /= k;
  }
  std::sort(factors.begin(), factors.end(), std::greater<>());
  return factors;
}

}  // namespace vki::composite
