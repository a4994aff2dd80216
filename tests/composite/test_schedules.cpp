// Schedules checked without any messaging, as IceT tests its radix-k partitions: a symbolic
// executor gives every rank, per image row, the set of ranks whose contribution it holds (a
// 64-bit mask, so P <= 64), runs all P schedules round by round and checks that every send meets
// exactly one receive, that no contribution is ever combined twice, and that the final regions
// tile the image with every rank's contribution in each row. It also measures rows sent per rank
// against the textbook cost of each strategy.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <initializer_list>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "composite/schedule.hpp"
#include "util/error.hpp"

namespace vki::composite {
namespace {

using Mask = uint64_t;

// Per rank and row, the ranks whose contribution that rank holds: [rank * height + row]. One
// State is reused across a whole sweep, because allocating (and, under ASan, poisoning) these
// buffers anew for each case would cost more than the checks.
struct State {
  uint32_t height = 0;
  std::vector<Mask> masks;
  std::vector<Mask> payload, saved;  // scratch: payloads of a round, the root's rows
  Mask* row(int rank) { return masks.data() + static_cast<size_t>(rank) * height; }
  const Mask* row(int rank) const { return masks.data() + static_cast<size_t>(rank) * height; }
};

struct Case {
  Strategy strategy;
  std::vector<uint32_t> radix;
  int ranks;
  uint32_t height;
};

std::string describe(const Case& c) {
  std::ostringstream out;
  out << strategy_name(c.strategy);
  if (!c.radix.empty()) {
    out << " radix ";
    for (size_t i = 0; i < c.radix.size(); ++i) out << (i ? "," : "") << c.radix[i];
  }
  out << ", P=" << c.ranks << ", H=" << c.height;
  return out.str();
}

struct Outcome {
  std::string error;  // empty when every check passed
  size_t rounds = 0;
  std::vector<uint64_t> rows_sent, rows_received, messages_sent;  // per rank, compositing only
};

// A transfer as both ends must describe it: (from, to, row_begin, row_end).
using Transfer = std::tuple<int, int, uint32_t, uint32_t>;

std::string check_region(const Region& region, int peer, int rank, int ranks, uint32_t height) {
  std::ostringstream out;
  if (peer < 0 || peer >= ranks || peer == rank) {
    out << "rank " << rank << " names bad peer " << peer;
  } else if (region.empty() || region.row_end > height) {
    out << "rank " << rank << " has region [" << region.row_begin << "," << region.row_end
        << ") with peer " << peer << ", empty or outside the image";
  }
  return out.str();
}

// Runs one round on every rank. What a rank sends is its state at the start of the round, so
// every payload is copied out before any receive is applied.
std::string run_round(const std::vector<const Round*>& rounds, ReceiveMode expected, State& state,
                      Outcome* counts) {
  const int ranks = static_cast<int>(rounds.size());
  std::vector<std::pair<Transfer, size_t>> sends;  // with the payload's offset in `payload`
  std::vector<Mask>& payload = state.payload;
  payload.clear();
  std::vector<Transfer> receives;
  for (int r = 0; r < ranks; ++r) {
    for (const Send& s : rounds[r]->sends) {
      if (std::string e = check_region(s.region, s.peer, r, ranks, state.height); !e.empty()) {
        return e;
      }
      sends.push_back({{r, s.peer, s.region.row_begin, s.region.row_end}, payload.size()});
      payload.insert(payload.end(), state.row(r) + s.region.row_begin,
                     state.row(r) + s.region.row_end);
      if (counts) {
        counts->rows_sent[r] += s.region.rows();
        counts->messages_sent[r] += 1;
      }
    }
    for (const Receive& v : rounds[r]->receives) {
      if (std::string e = check_region(v.region, v.peer, r, ranks, state.height); !e.empty()) {
        return e;
      }
      if (v.mode != expected) return "rank " + std::to_string(r) + " has the wrong receive mode";
      receives.emplace_back(v.peer, r, v.region.row_begin, v.region.row_end);
      if (counts) counts->rows_received[r] += v.region.rows();
    }
  }
  // Each send must meet exactly one receive and vice versa: equal as sorted lists, no repeats.
  // Then the i-th receive is the i-th send.
  std::sort(sends.begin(), sends.end());
  std::sort(receives.begin(), receives.end());
  std::vector<Transfer> sent;
  for (const auto& s : sends) sent.push_back(s.first);
  if (std::adjacent_find(sent.begin(), sent.end()) != sent.end()) {
    return "a region is sent twice to the same peer";
  }
  if (std::adjacent_find(receives.begin(), receives.end()) != receives.end()) {
    return "a region is received twice from the same peer";
  }
  if (sent != receives) {
    std::vector<Transfer> unmatched;
    std::set_symmetric_difference(sent.begin(), sent.end(), receives.begin(), receives.end(),
                                  std::back_inserter(unmatched));
    const Transfer& t = unmatched.front();
    return "transfer of rows [" + std::to_string(std::get<2>(t)) + "," +
           std::to_string(std::get<3>(t)) + ") from rank " + std::to_string(std::get<0>(t)) +
           " to rank " + std::to_string(std::get<1>(t)) + " has no matching " +
           (std::binary_search(sent.begin(), sent.end(), t) ? "receive" : "send");
  }
  for (size_t i = 0; i < receives.size(); ++i) {
    const auto& [from, to, begin, end] = receives[i];
    const Mask* incoming = payload.data() + sends[i].second - begin;  // indexed by row
    Mask* mine = state.row(to);
    for (uint32_t y = begin; y < end; ++y) {
      if (expected == ReceiveMode::Copy) {
        mine[y] = incoming[y];
      } else if ((mine[y] & incoming[y]) != 0) {
        return "rank " + std::to_string(to) + " row " + std::to_string(y) +
               ": a contribution is combined twice";
      } else {
        mine[y] |= incoming[y];
      }
    }
  }
  return "";
}

Mask all_ranks(int ranks) { return ranks == 64 ? ~Mask{0} : (Mask{1} << ranks) - 1; }

// Runs the schedules of all ranks, checks the final regions, then gathers to each of `roots`.
Outcome simulate(const Case& c, std::initializer_list<int> roots, State& state) {
  Outcome out;
  const int P = c.ranks;
  const uint32_t H = c.height;
  out.rows_sent.assign(P, 0);
  out.rows_received.assign(P, 0);
  out.messages_sent.assign(P, 0);
  std::vector<Schedule> schedules;
  for (int r = 0; r < P; ++r) {
    schedules.push_back(make_schedule(c.strategy, P, r, H, StrategyOptions{c.radix}));
  }
  out.rounds = schedules[0].rounds.size();
  for (const Schedule& s : schedules) {
    if (s.rounds.size() != out.rounds) return out.error = "ranks disagree on the round count", out;
  }
  state.height = H;
  state.masks.resize(static_cast<size_t>(P) * H);
  for (int r = 0; r < P; ++r) std::fill(state.row(r), state.row(r) + H, Mask{1} << r);

  for (size_t i = 0; i < out.rounds; ++i) {
    std::vector<const Round*> rounds;
    for (const Schedule& s : schedules) rounds.push_back(&s.rounds[i]);
    out.error = run_round(rounds, ReceiveMode::Combine, state, &out);
    if (!out.error.empty()) return out.error = "round " + std::to_string(i) + ": " + out.error, out;
  }

  std::vector<Region> finals;
  std::vector<int> owners(H, 0);
  for (int r = 0; r < P; ++r) {
    const Region f = schedules[r].final_region;
    finals.push_back(f);
    if (f.empty()) continue;
    if (f.row_end > H) return out.error = "final region outside the image", out;
    for (uint32_t y = f.row_begin; y < f.row_end; ++y) {
      ++owners[y];
      if (state.row(r)[y] != all_ranks(P)) {
        return out.error = "rank " + std::to_string(r) + " row " + std::to_string(y) +
                           " is final but not fully combined",
               out;
      }
    }
  }
  for (uint32_t y = 0; y < H; ++y) {
    if (owners[y] != 1) {
      return out.error = "row " + std::to_string(y) + " is in " + std::to_string(owners[y]) +
                         " final regions",
             out;
    }
  }

  // The gather writes only the root's rows, so restoring those lets each root start afresh.
  for (int root : roots) {
    state.saved.assign(state.row(root), state.row(root) + H);
    std::vector<Round> gather;
    for (int r = 0; r < P; ++r) gather.push_back(gather_round(finals, r, root));
    std::vector<const Round*> rounds;
    for (const Round& g : gather) rounds.push_back(&g);
    out.error = run_round(rounds, ReceiveMode::Copy, state, nullptr);
    if (!out.error.empty()) return out.error = "gather: " + out.error, out;
    for (uint32_t y = 0; y < H; ++y) {
      if (state.row(root)[y] != all_ranks(P)) {
        return out.error = "after the gather to " + std::to_string(root) + " it lacks row " +
                           std::to_string(y),
               out;
      }
    }
    std::copy(state.saved.begin(), state.saved.end(), state.row(root));
  }
  return out;
}

Outcome simulate(const Case& c) {
  State state;
  return simulate(c, {0}, state);
}

int ceil_log2(int p) {
  int k = 0;
  while ((1 << k) < p) ++k;
  return k;
}
int floor_pow2(int p) {
  int q = 1;
  while (q * 2 <= p) q *= 2;
  return q;
}

// |rows - H * (1 - 1/p)| <= 1, in integers.
bool within_a_row_of_share(uint64_t rows, uint32_t height, int p) {
  const int64_t scaled = static_cast<int64_t>(rows) * p;
  const int64_t ideal = static_cast<int64_t>(height) * (p - 1);
  return scaled - ideal <= p && ideal - scaled <= p;
}

// The cost each strategy must have (rows sent per rank, N = one image's rows).
std::string check_cost(const Case& c, const Outcome& o) {
  const int P = c.ranks;
  const uint32_t H = c.height;
  std::ostringstream bad;
  for (int r = 0; r < P; ++r) {
    const uint64_t sent = o.rows_sent[r];
    switch (c.strategy) {
      case Strategy::DirectSend:
      case Strategy::RadixK:
      case Strategy::Auto:
        // Direct send and radix-k both leave 1/P of the image at each rank, sending the rest.
        if (!within_a_row_of_share(sent, H, P)) bad << "rank " << r << " sent " << sent;
        break;
      case Strategy::BinarySwap: {
        const int group = floor_pow2(P);
        if (r >= group ? sent != H : !within_a_row_of_share(sent, H, group)) {
          bad << "rank " << r << " sent " << sent;
        }
        break;
      }
      case Strategy::BinaryTree:
        if (sent != (r == 0 ? 0 : H)) bad << "rank " << r << " sent " << sent;
        if (r == 0 && o.rows_received[0] != static_cast<uint64_t>(ceil_log2(P)) * H) {
          bad << "rank 0 received " << o.rows_received[0];
        }
        break;
    }
    if (!bad.str().empty()) return bad.str();
  }
  size_t rounds = 0;
  switch (c.strategy) {
    case Strategy::DirectSend:
      rounds = P > 1 ? 1 : 0;
      break;
    case Strategy::BinaryTree:
      rounds = static_cast<size_t>(ceil_log2(P));
      break;
    case Strategy::BinarySwap:
      rounds = static_cast<size_t>(ceil_log2(floor_pow2(P)) + (floor_pow2(P) < P ? 1 : 0));
      break;
    case Strategy::RadixK:
    case Strategy::Auto:
      rounds = c.radix.empty() ? automatic_radix(P).size() : c.radix.size();
      break;
  }
  if (o.rounds != rounds) return "rounds " + std::to_string(o.rounds);
  return "";
}

std::vector<std::vector<uint32_t>> explicit_radices(int ranks) {
  const std::vector<std::vector<uint32_t>> listed = {
      {2, 2, 2},          {4, 2},    {2, 4},  {8},     {3, 2},    {2, 3},    {3, 3},
      {2, 2, 2, 2, 2, 2}, {4, 4, 4}, {16, 4}, {4, 16}, {5, 3, 2}, {7, 2, 2}, {2, 2, 3, 5}};
  std::set<std::vector<uint32_t>> out;
  for (const auto& f : listed) {
    uint64_t product = 1;
    for (uint32_t k : f) product *= k;
    if (product == static_cast<uint64_t>(ranks)) out.insert(f);
  }
  if (ranks >= 2) {
    out.insert({static_cast<uint32_t>(ranks)});
    std::vector<uint32_t> primes;
    for (uint32_t rest = static_cast<uint32_t>(ranks), p = 2; rest > 1;) {
      if (rest % p == 0) {
        primes.push_back(p);
        rest /= p;
      } else {
        ++p;
      }
    }
    out.insert(primes);
    std::reverse(primes.begin(), primes.end());
    out.insert(primes);
  }
  return {out.begin(), out.end()};
}

TEST(Schedules, EveryStrategyCombinesEveryRankExactlyOnce) {
  const uint32_t heights[] = {1, 2, 3, 7, 61, 97, 128, 1000};
  int cases = 0;
  State state;
  for (int P = 1; P <= 64; ++P) {
    std::vector<Case> all;
    for (Strategy s : {Strategy::DirectSend, Strategy::BinaryTree, Strategy::BinarySwap,
                       Strategy::RadixK, Strategy::Auto}) {
      all.push_back({s, {}, P, 0});
    }
    for (const auto& f : explicit_radices(P)) all.push_back({Strategy::RadixK, f, P, 0});
    for (uint32_t H : heights) {
      for (Case c : all) {
        c.height = H;
        // The gather to the last rank exercises a root other than 0.
        const Outcome o = simulate(c, {0, P - 1}, state);
        ASSERT_EQ(o.error, "") << describe(c);
        ASSERT_EQ(check_cost(c, o), "") << describe(c);
        ++cases;
      }
    }
  }
  EXPECT_GT(cases, 3500);
}

TEST(Schedules, EmptyImageSendsNothing) {
  for (Strategy s : {Strategy::DirectSend, Strategy::BinaryTree, Strategy::BinarySwap,
                     Strategy::RadixK, Strategy::Auto}) {
    for (int r = 0; r < 6; ++r) {
      const Schedule schedule = make_schedule(s, 6, r, 0);
      for (const Round& round : schedule.rounds) {
        EXPECT_TRUE(round.sends.empty() && round.receives.empty()) << strategy_name(s);
      }
      EXPECT_TRUE(schedule.final_region.empty());
    }
  }
}

TEST(Schedules, SingleRankHasNoRoundsAndOwnsTheImage) {
  for (Strategy s : {Strategy::DirectSend, Strategy::BinaryTree, Strategy::BinarySwap,
                     Strategy::RadixK, Strategy::Auto}) {
    const Schedule schedule = make_schedule(s, 1, 0, 5);
    EXPECT_TRUE(schedule.rounds.empty()) << strategy_name(s);
    EXPECT_EQ(schedule.final_region, (Region{0, 5})) << strategy_name(s);
  }
}

// The numbers for the docs: an image of H = 960 rows divides evenly by every P below, so the
// measured fractions must equal the theory exactly.
TEST(Schedules, BytesPerRankMatchTheory) {
  const uint32_t H = 960;
  std::printf(
      "| strategy | P | factors | rounds | max messages sent | max sent / N | "
      "max received / N |\n| --- | --- | --- | --- | --- | --- | --- |\n");
  for (Strategy s :
       {Strategy::DirectSend, Strategy::BinaryTree, Strategy::BinarySwap, Strategy::Auto}) {
    for (int P : {2, 3, 4, 6, 8, 12, 16, 24, 32, 64}) {
      const Case c{s, {}, P, H};
      const Outcome o = simulate(c);
      ASSERT_EQ(o.error, "") << describe(c);
      const double sent = *std::max_element(o.rows_sent.begin(), o.rows_sent.end()) / double(H);
      const double received =
          *std::max_element(o.rows_received.begin(), o.rows_received.end()) / double(H);
      const uint64_t messages = *std::max_element(o.messages_sent.begin(), o.messages_sent.end());
      std::string factors = s == Strategy::Auto ? "" : "-";
      if (s == Strategy::Auto) {
        for (uint32_t k : automatic_radix(P)) {
          if (!factors.empty()) factors += ',';
          factors += std::to_string(k);
        }
      }
      std::printf("| %s | %d | %s | %zu | %llu | %.4f | %.4f |\n", strategy_name(s), P,
                  factors.c_str(), o.rounds, static_cast<unsigned long long>(messages), sent,
                  received);
      const double share = 1.0 - 1.0 / P;
      switch (s) {
        case Strategy::DirectSend:
        case Strategy::Auto:
          EXPECT_DOUBLE_EQ(sent, share) << describe(c);
          break;
        case Strategy::BinarySwap:
          // Folded ranks send a whole image; in the power-of-two case everyone sends 1 - 1/P.
          EXPECT_DOUBLE_EQ(sent, floor_pow2(P) == P ? share : 1.0) << describe(c);
          break;
        case Strategy::BinaryTree:
          EXPECT_DOUBLE_EQ(sent, 1.0) << describe(c);
          EXPECT_DOUBLE_EQ(received, ceil_log2(P)) << describe(c);
          break;
        case Strategy::RadixK:
          break;
      }
    }
  }
}

TEST(SplitRows, SpreadsTheRemainderOverTheFirstParts) {
  EXPECT_EQ(split_rows({0, 7}, 3), (std::vector<Region>{{0, 3}, {3, 5}, {5, 7}}));
  EXPECT_EQ(split_rows({10, 12}, 4), (std::vector<Region>{{10, 11}, {11, 12}, {12, 12}, {12, 12}}));
  EXPECT_EQ(split_rows({4, 4}, 2), (std::vector<Region>{{4, 4}, {4, 4}}));
  EXPECT_EQ(split_rows({0, 9}, 1), (std::vector<Region>{{0, 9}}));
  EXPECT_THROW(split_rows({0, 9}, 0), Error);
}

TEST(MakeSchedule, RejectsBadArguments) {
  EXPECT_THROW(make_schedule(Strategy::DirectSend, 0, 0, 10), UsageError);
  EXPECT_THROW(make_schedule(Strategy::DirectSend, 4, -1, 10), UsageError);
  EXPECT_THROW(make_schedule(Strategy::BinarySwap, 4, 4, 10), UsageError);
  EXPECT_THROW(make_schedule(Strategy::RadixK, 8, 0, 10, {{4, 1, 2}}), UsageError);
  try {
    make_schedule(Strategy::RadixK, 6, 0, 10, {{4, 2}});
    ADD_FAILURE() << "no error for factors whose product is not P";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "--radix 4,2: factors multiply to 8 but there are 6 ranks");
  }
  // Factors belong to radix-k only: auto always chooses its own.
  EXPECT_NO_THROW(make_schedule(Strategy::Auto, 6, 0, 10, {{4, 2}}));
}

TEST(GatherRound, SkipsEmptyRegionsAndChecksRanks) {
  const std::vector<Region> finals = {{0, 2}, {}, {2, 5}};
  EXPECT_TRUE(gather_round(finals, 1).sends.empty());
  const Round at_root = gather_round(finals, 0);
  ASSERT_EQ(at_root.receives.size(), 1u);
  EXPECT_EQ(at_root.receives[0].peer, 2);
  EXPECT_EQ(at_root.receives[0].region, (Region{2, 5}));
  EXPECT_EQ(at_root.receives[0].mode, ReceiveMode::Copy);
  EXPECT_THROW(gather_round(finals, 3), UsageError);
  EXPECT_THROW(gather_round(finals, 0, 3), UsageError);
}

TEST(ParseStrategy, AcceptsTheDocumentedSpellings) {
  for (Strategy s : {Strategy::DirectSend, Strategy::BinaryTree, Strategy::BinarySwap,
                     Strategy::RadixK, Strategy::Auto}) {
    EXPECT_EQ(parse_strategy(strategy_name(s)), s);
  }
  EXPECT_STREQ(strategy_name(Strategy::RadixK), "radix-k");
  try {
    parse_strategy("x");
    ADD_FAILURE() << "no error for 'x'";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(),
                 "--strategy: expected direct-send, binary-tree, binary-swap, radix-k or auto, "
                 "got 'x'");
  }
  EXPECT_THROW(parse_strategy(""), UsageError);
  EXPECT_THROW(parse_strategy("Direct-Send"), UsageError);
}

TEST(ParseRadix, ParsesFactorsAndNamesTheFlag) {
  EXPECT_EQ(parse_radix("4,2"), (std::vector<uint32_t>{4, 2}));
  EXPECT_EQ(parse_radix("8"), (std::vector<uint32_t>{8}));
  for (const char* bad : {"", "4,", ",4", "4,1", "0", "a", "4;2", "-2", "4, 2", "99999999999"}) {
    try {
      parse_radix(bad);
      ADD_FAILURE() << "no error for '" << bad << "'";
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find("--radix"), std::string::npos) << e.what();
    }
  }
}

TEST(AutomaticRadix, TakesTheLargestFactorUpToEight) {
  using F = std::vector<uint32_t>;
  EXPECT_EQ(automatic_radix(1), F{});
  EXPECT_EQ(automatic_radix(2), F{2});
  EXPECT_EQ(automatic_radix(6), F{6});  // P <= 8: one round of direct send
  EXPECT_EQ(automatic_radix(7), F{7});
  EXPECT_EQ(automatic_radix(8), F{8});
  EXPECT_EQ(automatic_radix(9), (F{3, 3}));
  EXPECT_EQ(automatic_radix(12), (F{6, 2}));
  EXPECT_EQ(automatic_radix(16), (F{8, 2}));
  EXPECT_EQ(automatic_radix(24), (F{8, 3}));
  EXPECT_EQ(automatic_radix(64), (F{8, 8}));
  EXPECT_EQ(automatic_radix(128), (F{8, 8, 2}));
  EXPECT_EQ(automatic_radix(22), (F{11, 2}));  // a prime above 8 is its own round
  EXPECT_EQ(automatic_radix(143), (F{13, 11}));
  EXPECT_THROW(automatic_radix(0), UsageError);
  for (int P = 1; P <= 5000; ++P) {
    uint64_t product = 1;
    for (uint32_t k : automatic_radix(P)) {
      ASSERT_GE(k, 2u);
      product *= k;
    }
    ASSERT_EQ(product, static_cast<uint64_t>(P));
  }
}

}  // namespace
}  // namespace vki::composite
