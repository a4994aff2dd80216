// Direct send: the image rows are cut into P blocks with split_rows; rank r owns block r, sends
// block j to rank j and receives block r from every other rank, all in one round. Fewest rounds
// and the least data per rank ((P-1)/P of an image), at the price of P-1 messages per rank, which
// is why radix-k uses it only inside small groups. Any P; with more ranks than rows some blocks
// are empty and are never sent.
#include <cstddef>
#include <utility>
#include <vector>

#include "composite/schedules/strategies.hpp"

namespace vki::composite::schedules {

Schedule direct_send(int ranks, int rank, uint32_t height, const StrategyOptions& /*options*/) {
  Schedule schedule;
  const std::vector<Region> blocks = split_rows(Region{0, height}, static_cast<uint32_t>(ranks));
  const Region mine = blocks[static_cast<size_t>(rank)];
  if (ranks > 1) {
    Round round;
    round.sends.reserve(static_cast<size_t>(ranks - 1));
    round.receives.reserve(static_cast<size_t>(ranks - 1));
    for (int peer = 0; peer < ranks; ++peer) {
      if (peer == rank) continue;
      const Region theirs = blocks[static_cast<size_t>(peer)];
      if (!theirs.empty()) round.sends.push_back({peer, theirs});
      if (!mine.empty()) round.receives.push_back({peer, mine, ReceiveMode::Combine});
    }
    schedule.rounds.push_back(std::move(round));
  }
  schedule.final_region = mine;
  return schedule;
}

}  // namespace vki::composite::schedules
