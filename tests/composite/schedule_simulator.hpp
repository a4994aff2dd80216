// The symbolic executor behind test_schedules: it runs the schedules of all P ranks with no
// messaging. Every rank holds, per image row, the set of ranks whose contribution it has (a
// 64-bit mask, so P <= 64), initially only its own; round by round, every send carries the
// sender's state at the start of the round, Combine requires the incoming and local sets to be
// disjoint (else a contribution would be counted twice) and unites them, Copy overwrites. It
// checks that each send meets exactly one receive in the same round and vice versa, that the
// final regions tile the image with every rank's contribution in each row, and that a gather to
// each given root leaves the root with the whole image; and it counts what each rank sends.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include "composite/schedule.hpp"

namespace vki::composite::test {

using Mask = uint64_t;

// Per rank and row, the ranks whose contribution that rank holds: [rank * height + row]. One
// State is reused across a whole sweep, because allocating (and, under ASan, poisoning) these
// buffers anew for each case would cost more than the checks.
struct State {
  uint32_t height = 0;
  std::vector<Mask> masks;
  // Scratch, kept for its capacity: a round's transfers (packed) with payload offsets, its
  // payloads, and the root's rows saved around a gather.
  std::vector<std::pair<uint64_t, size_t>> sends;
  std::vector<uint64_t> sent, receives;
  std::vector<Mask> payload, saved;
  Mask* row(int rank) { return masks.data() + static_cast<size_t>(rank) * height; }
  const Mask* row(int rank) const { return masks.data() + static_cast<size_t>(rank) * height; }
};

struct Case {
  Strategy strategy;
  std::vector<uint32_t> radix;
  int ranks;        // 1..64
  uint32_t height;  // < 65536
};

std::string describe(const Case& c);

struct Outcome {
  std::string error;  // empty when every check passed
  size_t rounds = 0;
  std::vector<uint64_t> rows_sent, rows_received, messages_sent;  // per rank, compositing only
};

// Runs the schedules of all ranks, checks the final regions, then gathers to each of `roots`.
Outcome simulate(const Case& c, std::initializer_list<int> roots, State& state);
Outcome simulate(const Case& c);  // gathers to rank 0

}  // namespace vki::composite::test
