// Binary swap: pairs of ranks exchange halves of their current region, so after log2 P rounds
// each rank owns 1/P of the image, fully combined, having sent (1 - 1/P) of an image.
//
// It needs a power of two, so for other P the extra ranks are folded into the power-of-two group
// first (as IceT's bswap does): with P' the largest power of two <= P, rank r >= P' sends its
// whole image to r - P' in a first round and takes no further part (its final region is empty);
// ranks r < P - P' combine that image. Then, in swap round k, partner = r XOR 2^k; the current
// region is halved with split_rows, the rank with bit k clear keeps the first half and sends the
// second, its partner the reverse. The fold costs one extra round and a full image for the
// folded pairs; radix-k handles such P without it.
#include <cstddef>
#include <utility>
#include <vector>

#include "composite/schedules/strategies.hpp"

namespace vki::composite::schedules {

Schedule binary_swap(int ranks, int rank, uint32_t height, const StrategyOptions& /*options*/) {
  Schedule schedule;
  int group = 1;  // P', the largest power of two <= P
  while (group <= ranks / 2) group *= 2;

  Region current{0, height};
  if (group < ranks) {
    Round fold;
    if (!current.empty()) {
      if (rank >= group) {
        fold.sends.push_back({rank - group, current});
      } else if (rank + group < ranks) {
        fold.receives.push_back({rank + group, current, ReceiveMode::Combine});
      }
    }
    schedule.rounds.push_back(std::move(fold));
  }
  const bool folded_away = rank >= group;
  if (folded_away) current = Region{};

  for (int bit = 1; bit < group; bit *= 2) {
    Round round;
    if (!folded_away) {
      const std::vector<Region> halves = split_rows(current, 2);
      const bool lower = (rank & bit) == 0;
      const Region keep = halves[lower ? 0 : 1], give = halves[lower ? 1 : 0];
      const int partner = rank ^ bit;
      if (!give.empty()) round.sends.push_back({partner, give});
      if (!keep.empty()) round.receives.push_back({partner, keep, ReceiveMode::Combine});
      current = keep;
    }
    schedule.rounds.push_back(std::move(round));
  }
  schedule.final_region = current;
  return schedule;
}

}  // namespace vki::composite::schedules
