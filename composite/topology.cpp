#include "composite/topology.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "util/error.hpp"

namespace vki::composite {
namespace {

void check_links(const PlacementProblem& problem, const LinkBandwidth& links) {
  VKI_REQUIRE(links.devices == problem.ranks &&
                  links.gbps.size() == static_cast<size_t>(links.devices) * links.devices,
              UsageError,
              "link matrix of " << links.devices << " devices for " << problem.ranks << " ranks");
  for (int a = 0; a < links.devices; ++a)
    for (int b = 0; b < links.devices; ++b)
      VKI_REQUIRE(a == b || (std::isfinite(links.at(a, b)) && links.at(a, b) > 0), UsageError,
                  "link " << a << "-" << b << ": bandwidth " << links.at(a, b)
                          << " GB/s is not positive and finite");
}

// Bytes each rank sends per round and to whom: the part of the model that does not depend on
// the placement, computed once.
struct Transfer {
  int from, to;
  double bytes;
};
using RoundTransfers = std::vector<Transfer>;

std::vector<RoundTransfers> transfers(const PlacementProblem& p) {
  std::vector<RoundTransfers> rounds;
  for (int r = 0; r < p.ranks; ++r) {
    Schedule s = make_schedule(p.strategy, p.ranks, r, p.height, p.options);
    if (rounds.size() < s.rounds.size()) rounds.resize(s.rounds.size());
    for (size_t k = 0; k < s.rounds.size(); ++k)
      for (const Send& send : s.rounds[k].sends)
        rounds[k].push_back(
            {r, send.peer, double(send.region.rows()) * p.width * p.bytes_per_pixel});
  }
  return rounds;
}

double model(const std::vector<RoundTransfers>& rounds, const LinkBandwidth& links,
             const std::vector<int>& placement, int ranks) {
  double total = 0;
  std::vector<double> busy(static_cast<size_t>(ranks));
  for (const RoundTransfers& round : rounds) {
    std::fill(busy.begin(), busy.end(), 0.0);
    for (const Transfer& t : round)
      busy[t.from] += t.bytes / (links.at(placement[t.from], placement[t.to]) * 1e9);
    total += *std::max_element(busy.begin(), busy.end());
  }
  return total;
}

}  // namespace

double modeled_seconds(const PlacementProblem& problem, const LinkBandwidth& links,
                       const std::vector<int>& placement) {
  check_links(problem, links);
  VKI_REQUIRE(placement.size() == static_cast<size_t>(problem.ranks), UsageError,
              "placement of " << placement.size() << " ranks for " << problem.ranks);
  return model(transfers(problem), links, placement, problem.ranks);
}

std::vector<int> best_placement(const PlacementProblem& problem, const LinkBandwidth& links) {
  check_links(problem, links);
  const std::vector<RoundTransfers> rounds = transfers(problem);
  std::vector<int> placement(static_cast<size_t>(problem.ranks));
  std::iota(placement.begin(), placement.end(), 0);
  std::vector<int> best = placement;
  double best_time = model(rounds, links, best, problem.ranks);
  // A placement must beat the best by more than rounding to replace it, so ties keep the
  // earliest (the identity first).
  auto consider = [&](const std::vector<int>& candidate) {
    double t = model(rounds, links, candidate, problem.ranks);
    if (t < best_time * (1 - 1e-12)) best_time = t, best = candidate;
  };
  if (problem.ranks <= 8) {
    while (std::next_permutation(placement.begin(), placement.end())) consider(placement);
    return best;
  }
  for (bool improved = true; improved;) {
    improved = false;
    for (int a = 0; a < problem.ranks; ++a)
      for (int b = a + 1; b < problem.ranks; ++b) {
        std::vector<int> candidate = best;
        std::swap(candidate[a], candidate[b]);
        double before = best_time;
        consider(candidate);
        improved = improved || best_time < before;
      }
  }
  return best;
}

}  // namespace vki::composite
