// The symbolic schedule executor; see schedule_simulator.hpp for what it checks.
#include "tests/composite/schedule_simulator.hpp"

#include <algorithm>
#include <cstdint>
#include <iterator>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace vki::composite::test {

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

namespace {

// A transfer as both ends must describe it, packed into one integer so that sorting and
// comparing thousands of them per round stays cheap even in unoptimized builds:
// from | to | row_begin | row_end, 16 bits each (P <= 64 and H < 65536 here).
using Transfer = uint64_t;
Transfer transfer(int from, int to, Region region) {
  return uint64_t(from) << 48 | uint64_t(to) << 32 | uint64_t(region.row_begin) << 16 |
         region.row_end;
}
int transfer_from(Transfer t) { return int(t >> 48); }
int transfer_to(Transfer t) { return int(t >> 32 & 0xffff); }
uint32_t transfer_begin(Transfer t) { return uint32_t(t >> 16 & 0xffff); }
uint32_t transfer_end(Transfer t) { return uint32_t(t & 0xffff); }

// "" when the peer and region are ones a rank may name in a transfer.
std::string check_region(const Region& region, int peer, int rank, int ranks, uint32_t height) {
  if (peer >= 0 && peer < ranks && peer != rank && !region.empty() && region.row_end <= height) {
    return "";
  }
  std::ostringstream out;
  out << "rank " << rank << " names peer " << peer << " and region [" << region.row_begin << ","
      << region.row_end << "): bad peer, or empty or outside the image";
  return out.str();
}

// Runs one round on every rank. What a rank sends is its state at the start of the round, so
// every payload is copied out before any receive is applied.
std::string run_round(const std::vector<const Round*>& rounds, ReceiveMode expected, State& state,
                      Outcome* counts) {
  const int ranks = static_cast<int>(rounds.size());
  auto& sends = state.sends;  // with each payload's offset in `payload`
  auto& payload = state.payload;
  auto& sent = state.sent;
  auto& receives = state.receives;
  sends.clear();
  payload.clear();
  sent.clear();
  receives.clear();
  for (int r = 0; r < ranks; ++r) {
    for (const Send& s : rounds[r]->sends) {
      if (std::string e = check_region(s.region, s.peer, r, ranks, state.height); !e.empty()) {
        return e;
      }
      sends.push_back({transfer(r, s.peer, s.region), payload.size()});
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
      receives.push_back(transfer(v.peer, r, v.region));
      if (counts) counts->rows_received[r] += v.region.rows();
    }
  }
  // Each send must meet exactly one receive and vice versa: equal as sorted lists, no repeats.
  // Then the i-th receive is the i-th send.
  std::sort(sends.begin(), sends.end());
  std::sort(receives.begin(), receives.end());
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
    const Transfer t = unmatched.front();
    return "transfer of rows [" + std::to_string(transfer_begin(t)) + "," +
           std::to_string(transfer_end(t)) + ") from rank " + std::to_string(transfer_from(t)) +
           " to rank " + std::to_string(transfer_to(t)) + " has no matching " +
           (std::binary_search(sent.begin(), sent.end(), t) ? "receive" : "send");
  }
  for (size_t i = 0; i < receives.size(); ++i) {
    const int to = transfer_to(receives[i]);
    const uint32_t begin = transfer_begin(receives[i]), end = transfer_end(receives[i]);
    const Mask* incoming = payload.data() + sends[i].second;
    Mask* mine = state.row(to) + begin;
    for (uint32_t y = 0; y < end - begin; ++y) {
      if (expected == ReceiveMode::Copy) {
        mine[y] = incoming[y];
      } else if ((mine[y] & incoming[y]) != 0) {
        return "rank " + std::to_string(to) + " row " + std::to_string(begin + y) +
               ": a contribution is combined twice";
      } else {
        mine[y] |= incoming[y];
      }
    }
  }
  return "";
}

Mask all_ranks(int ranks) { return ranks == 64 ? ~Mask{0} : (Mask{1} << ranks) - 1; }

}  // namespace

// Runs the schedules of all ranks, checks the final regions, then gathers to each of `roots`.
Outcome simulate(const Case& c, std::initializer_list<int> roots, State& state) {
  Outcome out;
  const int P = c.ranks;
  const uint32_t H = c.height;
  if (P < 1 || P > 64 || H >= 65536) return out.error = "case outside P <= 64, H < 65536", out;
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

}  // namespace vki::composite::test
