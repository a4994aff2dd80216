// Binary tree: full images are reduced pairwise to rank 0 along a binomial tree. In round k, a
// rank whose id modulo 2^(k+1) is 2^k sends its whole image to r - 2^k and is then done; a rank
// whose id modulo 2^(k+1) is 0 combines the image of r + 2^k, if that rank exists. It takes
// ceil(log2 P) rounds and rank 0 receives that many full images, so it moves far more data than
// the splitting strategies; it is here as the simple baseline and because its result needs no
// gather. Any P.
#include <cstdint>
#include <utility>

#include "composite/schedules/strategies.hpp"

namespace vki::composite::schedules {

Schedule binary_tree(int ranks, int rank, uint32_t height, const StrategyOptions& /*options*/) {
  Schedule schedule;
  const Region full{0, height};
  // 64-bit, so 2 * step cannot overflow for rank counts near INT_MAX.
  const int64_t r = rank, p = ranks;
  for (int64_t step = 1; step < p; step *= 2) {  // step = 2^k
    Round round;
    if (!full.empty()) {
      if (r % (2 * step) == step) {
        round.sends.push_back({static_cast<int>(r - step), full});
      } else if (r % (2 * step) == 0 && r + step < p) {
        round.receives.push_back({static_cast<int>(r + step), full, ReceiveMode::Combine});
      }
    }
    schedule.rounds.push_back(std::move(round));
  }
  schedule.final_region = rank == 0 ? full : Region{};
  return schedule;
}

}  // namespace vki::composite::schedules
