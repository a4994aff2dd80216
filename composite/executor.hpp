// The one executor: runs any schedule over any transport with any combine backend. Per round it
// posts every receive, encodes and posts every send, then combines each message as it arrives.
// Messages are host buffers, or device buffers of the combine backend for a GPU transport.
// A region that is all background travels as an empty message, which the receiver skips.
#pragma once

#include <cstdint>
#include <vector>

#include "composite/codec.hpp"
#include "composite/composite_buffers.hpp"
#include "composite/key_image.hpp"
#include "composite/schedule.hpp"
#include "composite/transport.hpp"

namespace vki::composite {

struct CompositeOptions {
  Strategy strategy = Strategy::Auto;
  StrategyOptions strategy_options;
  Codec codec = Codec::Exact;
  bool gather = true;  // bring the final regions to `root`; false leaves them distributed
  int root = 0;
  bool drop_empty_ranks = true;  // ranks with an empty image sit out (see executor.cpp)
};

struct RoundStats {
  double ms = 0;
  double combine_ms = 0;  // decoding and combining received messages; the rest is encode + transfer
  uint64_t bytes_sent = 0, bytes_received = 0;
  uint64_t messages_sent = 0, empty_messages_sent = 0;
  uint64_t pixels_combined = 0;
};

struct CompositeStats {
  std::vector<RoundStats> rounds;  // the schedule's rounds, then the gather if any
  double total_ms = 0;
  // What this rank owns after compositing (the whole image on the root after a gather).
  Region final_region;
  int participants = 0;                  // ranks that took part in the rounds
  Strategy strategy = Strategy::RadixK;  // the schedule that ran: Auto resolved (strategy_for)
  uint64_t bytes_sent() const;
  uint64_t bytes_received() const;
};

// What run_composite runs for `options.strategy`: itself, except Auto over a latency-bound
// transport (Transport::latency_bound), which is the binary tree: P - 1 messages in all against
// radix-k's P(P - 1) for P <= 8 (docs/performance.md measured 2.97 against 7.42 ms on 4 ranks
// sharing an H200 over cuda-ipc).
Strategy strategy_for(const Transport& transport, const CompositeOptions& options);

// Collective over `transport`: every rank calls it with its own image of the same size.
// Host messages live in `buffers`, which a rank compositing frame after frame keeps.
// `image_is_empty` lets a rank that rendered nothing in view (known without reading the image
// back) drop out of the schedule.
CompositeStats run_composite(Transport& transport, KeyImage& image, const CompositeOptions& options,
                             CompositeBuffers& buffers, bool image_is_empty = false);

}  // namespace vki::composite
