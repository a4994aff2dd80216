// Schedules checked without any messaging, as IceT tests its radix-k partitions: every strategy,
// P = 1..64 and a range of image heights (including more ranks than rows) run through the
// symbolic executor of schedule_simulator.hpp, the rows each rank sends are held to the textbook
// cost of its strategy, and the parsing and argument checks of schedule.hpp are pinned down.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <initializer_list>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "composite/schedule.hpp"
#include "tests/composite/schedule_simulator.hpp"
#include "util/error.hpp"

namespace vki::composite {
namespace {

using test::Case;
using test::describe;
using test::Outcome;
using test::simulate;
using test::State;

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
