// Compositing strategies as data. A strategy is a pure function (rank count P, rank r, image
// height) -> Schedule: a list of rounds, each a set of sends (a region of my image to a peer)
// and receives (a region from a peer, min-combined into mine, or copied for the gather). One
// executor runs any schedule over any transport with any combine backend; schedules are tested
// without any messaging (tests/composite/test_schedules.cpp).
//
// Regions are contiguous blocks of whole rows [row_begin, row_end) of the W x H image, so a
// region is also one contiguous range of row-major pixels. A region may be empty (more ranks
// than rows).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace vki::composite {

struct Region {
  uint32_t row_begin = 0, row_end = 0;
  uint32_t rows() const { return row_end - row_begin; }
  bool empty() const { return row_end <= row_begin; }
  bool operator==(const Region&) const = default;
};

// Splits `region` into `parts` contiguous blocks whose row counts differ by at most one (the
// first `rows % parts` blocks get the extra row). Used by every strategy.
std::vector<Region> split_rows(Region region, uint32_t parts);

enum class ReceiveMode { Combine, Copy };

struct Send {
  int peer;
  Region region;
};
struct Receive {
  int peer;
  Region region;
  ReceiveMode mode = ReceiveMode::Combine;
};
struct Round {
  std::vector<Send> sends;
  std::vector<Receive> receives;
};

struct Schedule {
  std::vector<Round> rounds;
  Region final_region;  // what this rank owns, fully combined, after the last round
};

// Auto is radix-k with automatic_radix(P): for P <= 8 that is direct send in one round; above,
// rounds of k close to 8 (the executor runs the binary tree instead over a latency-bound
// transport: executor.hpp). Every strategy gives all ranks the same number of rounds (some empty).
enum class Strategy { DirectSend, BinaryTree, BinarySwap, RadixK, Auto };

struct StrategyOptions {
  std::vector<uint32_t> radix;  // radix-k factors; empty = automatic (target k = 8); not for Auto
};

// The schedule of rank `rank` of `ranks` for an image of `height` rows (compositing only; the
// gather is separate, below). Throws UsageError for invalid arguments (ranks < 1, rank out of
// range, radix factors whose product is not the rank count or a factor < 2).
Schedule make_schedule(Strategy strategy, int ranks, int rank, uint32_t height,
                       const StrategyOptions& options = {});

// The extra round that brings every rank's final region to `root` (ReceiveMode::Copy); empty
// regions are not sent. `final_regions[r]` is rank r's Schedule::final_region.
Round gather_round(const std::vector<Region>& final_regions, int rank, int root = 0);

Strategy parse_strategy(const std::string& text);
const char* strategy_name(Strategy strategy);
std::vector<uint32_t> parse_radix(const std::string& text);  // "4,2"

// The radix-k factors used for `ranks` when none are given (documented in the .cpp).
std::vector<uint32_t> automatic_radix(int ranks);

}  // namespace vki::composite
