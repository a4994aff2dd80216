// Topology-aware placement (the paper's section 3.7): which device plays which schedule rank, so
// that the rounds that move the most bytes run over the fastest links. Schedules are data, so a
// placement is judged by a model of the rounds, with no messaging: each rank's sends in a round
// go one after another over the link between its device and its peer's, a round lasts as long as
// its slowest rank, and rounds add up. The link bandwidths come from the machine (measured peer to
// peer, or cudaDeviceGetP2PAttribute); placed_transport.hpp runs a schedule under a placement.
#pragma once

#include <cstdint>
#include <vector>

#include "composite/schedule.hpp"

namespace vki::composite {

// Symmetric GB/s between devices; the diagonal is unused.
struct LinkBandwidth {
  int devices = 0;
  std::vector<double> gbps;  // devices x devices, row-major
  double at(int a, int b) const { return gbps[static_cast<size_t>(a) * devices + b]; }
};

struct PlacementProblem {
  Strategy strategy = Strategy::BinarySwap;
  StrategyOptions options;
  int ranks = 1;
  uint32_t width = 1, height = 1;
  uint32_t bytes_per_pixel = 8;  // the exact codec
};

// Modeled seconds of the schedule when schedule rank r runs on device placement[r].
double modeled_seconds(const PlacementProblem& problem, const LinkBandwidth& links,
                       const std::vector<int>& placement);

// The placement with the smallest modeled time (ties keep the identity's order): every
// permutation for up to 8 ranks (8! = 40320 models, milliseconds), pairwise swaps from the
// identity beyond. Throws UsageError when the matrix does not have one device per rank or has a
// link that is not positive and finite.
std::vector<int> best_placement(const PlacementProblem& problem, const LinkBandwidth& links);

}  // namespace vki::composite
