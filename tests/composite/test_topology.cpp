// Topology-aware placement: the model prefers fast links for the heavy rounds, ties keep the
// identity, bad inputs are refused, and a placed transport composites the same image.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "composite/cpu_combine.hpp"
#include "composite/executor.hpp"
#include "composite/local_transport.hpp"
#include "composite/placed_transport.hpp"
#include "composite/topology.hpp"
#include "render/key.hpp"
#include "util/error.hpp"

namespace vki::composite {
namespace {

LinkBandwidth uniform(int n, double gbps) { return {n, std::vector<double>(size_t(n) * n, gbps)}; }

// A DGX-1-like mesh: GPU i and i+4 share the fastest link, each quad {0..3}, {4..7} is fully
// connected at half that, everything else goes through the host.
LinkBandwidth cube_mesh() {
  LinkBandwidth links = uniform(8, 10);
  for (int a = 0; a < 8; ++a)
    for (int b = 0; b < 8; ++b) {
      if (a / 4 == b / 4) links.gbps[a * 8 + b] = 25;
      if (a % 4 == b % 4 && a != b) links.gbps[a * 8 + b] = 50;
    }
  return links;
}

PlacementProblem binary_swap(int ranks) {
  PlacementProblem p;
  p.strategy = Strategy::BinarySwap;
  p.ranks = ranks;
  p.width = 1024;
  p.height = 1024;
  return p;
}

std::vector<int> identity(int n) {
  std::vector<int> v(n);
  std::iota(v.begin(), v.end(), 0);
  return v;
}

TEST(Topology, UniformLinksKeepTheIdentity) {
  for (int ranks : {2, 3, 5, 8}) {
    EXPECT_EQ(best_placement(binary_swap(ranks), uniform(ranks, 40)), identity(ranks)) << ranks;
  }
}

TEST(Topology, TheHeaviestRoundGetsTheFastestLinks) {
  const LinkBandwidth links = cube_mesh();
  const PlacementProblem p = binary_swap(8);
  const std::vector<int> best = best_placement(p, links);
  std::vector<int> sorted = best;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(sorted, identity(8)) << "a permutation";
  // Binary swap's first round exchanges half the image between ranks 2i and 2i+1.
  for (int i = 0; i < 4; ++i) EXPECT_EQ(links.at(best[2 * i], best[2 * i + 1]), 50) << i;
  const double naive = modeled_seconds(p, links, identity(8));
  const double placed = modeled_seconds(p, links, best);
  EXPECT_LT(placed, naive * 0.8) << "naive " << naive << " s, placed " << placed << " s";
  // 4 MiB at 50 GB/s, then 2 MiB and 1 MiB at 25 GB/s.
  EXPECT_NEAR(placed, (4 << 20) / 50e9 + (2 << 20) / 25e9 + (1 << 20) / 25e9, 1e-9);
}

TEST(Topology, OtherStrategiesAndOddCountsGiveValidPlacements) {
  for (Strategy s : {Strategy::DirectSend, Strategy::BinaryTree, Strategy::RadixK}) {
    for (int ranks : {3, 6}) {
      PlacementProblem p = binary_swap(ranks);
      p.strategy = s;
      LinkBandwidth links = uniform(ranks, 10);
      links.gbps[1] = links.gbps[ranks] = 80;  // one fast link, 0-1
      std::vector<int> best = best_placement(p, links);
      EXPECT_LE(modeled_seconds(p, links, best), modeled_seconds(p, links, identity(ranks)));
      std::sort(best.begin(), best.end());
      EXPECT_EQ(best, identity(ranks));
    }
  }
}

TEST(Topology, BadInputsAreRefused) {
  const PlacementProblem p = binary_swap(4);
  EXPECT_THROW(best_placement(p, uniform(3, 10)), UsageError);
  LinkBandwidth zero = uniform(4, 10);
  zero.gbps[1] = 0;
  EXPECT_THROW(best_placement(p, zero), UsageError);
  EXPECT_THROW(modeled_seconds(p, uniform(4, 10), {0, 1, 2}), UsageError);
  EXPECT_THROW(run_local_ranks(2,
                               [](Transport& t) {
                                 PlacedTransport placed(t, {0, 0});
                               }),
               UsageError);
}

// Rank r's image: ~half background, random depths with ties across ranks.
std::vector<uint64_t> image_of(int rank, uint32_t w, uint32_t h) {
  std::mt19937 rng(77 + rank);
  std::vector<uint64_t> keys(uint64_t{w} * h, kBackgroundKey);
  for (auto& k : keys)
    if (rng() % 2) k = make_key(1.0f + float(rng() % 8), rng() & 0xffffff);
  return keys;
}

TEST(Topology, APlacedTransportCompositesTheSameImage) {
  const uint32_t w = 19, h = 13;
  const int ranks = 6;
  std::vector<uint64_t> expected(uint64_t{w} * h, kBackgroundKey);
  for (int r = 0; r < ranks; ++r) combine_min(expected, image_of(r, w, h));
  std::vector<int> placement = {3, 0, 5, 1, 4, 2};
  for (Strategy s : {Strategy::BinarySwap, Strategy::RadixK, Strategy::DirectSend}) {
    std::vector<uint64_t> root;
    run_local_ranks(ranks, [&](Transport& t) {
      PlacedTransport placed(t, placement);
      EXPECT_EQ(placement[placed.rank()], t.rank());
      CpuKeyImage image(w, h, image_of(t.rank(), w, h));
      CompositeOptions options;
      options.strategy = s;
      CompositeBuffers buffers;
      run_composite(placed, image, options, buffers);
      if (placed.rank() == 0) root = image.keys();
    });
    EXPECT_EQ(root, expected) << strategy_name(s);
  }
}

}  // namespace
}  // namespace vki::composite
