// Radix-k (Peterka et al., as in IceT's radixk.c): P = k_1 * ... * k_m and rank r is written in
// mixed radix, digit i in [0, k_i) with digit 1 the least significant. Round i is direct send
// inside the group of k_i ranks that differ from r only in digit i: the current region (the same
// on every group member, since it depends only on earlier digits) is cut into k_i parts with
// split_rows; the member with digit d keeps part d, sends part j to the member with digit j and
// combines part d from every other member. Each rank sends (1 - 1/P) of an image in total, as in
// direct send, but in m rounds of k_i - 1 messages instead of one round of P - 1 messages.
// Any P works: the factors multiply to P, and a prime P is a single round of direct send.
//
// Strategy::Auto is this generator with automatic_radix(P) (schedule.cpp): for P <= 8 that is
// direct send in one round; above, rounds of k close to 8.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "composite/schedules/strategies.hpp"
#include "util/error.hpp"

namespace vki::composite::schedules {

namespace {

std::string joined(const std::vector<uint32_t>& factors) {
  std::ostringstream out;
  for (size_t i = 0; i < factors.size(); ++i) out << (i ? "," : "") << factors[i];
  return out.str();
}

// Checks the given factors against the rank count; returns them, or the automatic ones.
std::vector<uint32_t> factors_for(int ranks, const std::vector<uint32_t>& given) {
  if (given.empty()) return automatic_radix(ranks);
  uint64_t product = 1;
  bool overflow = false;
  for (uint32_t k : given) {
    VKI_REQUIRE(k >= 2, UsageError, "--radix " << joined(given) << ": factors must be at least 2");
    // Saturate instead of wrapping, so a huge product cannot wrap around to P.
    if (product > UINT64_MAX / k) overflow = true;
    product = overflow ? UINT64_MAX : product * k;
  }
  VKI_REQUIRE(
      !overflow && product == static_cast<uint64_t>(ranks), UsageError,
      "--radix " << joined(given) << ": factors multiply to "
                 << (overflow ? "more than " + std::to_string(UINT64_MAX) : std::to_string(product))
                 << " but there are " << ranks << " ranks");
  return given;
}

}  // namespace

Schedule radix_k(int ranks, int rank, uint32_t height, const StrategyOptions& options) {
  const std::vector<uint32_t> factors = factors_for(ranks, options.radix);
  Schedule schedule;
  Region current{0, height};
  int stride = 1;  // product of the factors before digit i: the rank distance of one digit step
  for (uint32_t k : factors) {
    const int radix = static_cast<int>(k);
    const int digit = (rank / stride) % radix;
    const int base = rank - digit * stride;  // the group member with digit 0
    const std::vector<Region> parts = split_rows(current, k);
    const Region keep = parts[static_cast<size_t>(digit)];
    Round round;
    round.sends.reserve(k - 1);
    round.receives.reserve(k - 1);
    for (int j = 0; j < radix; ++j) {
      if (j == digit) continue;
      const int peer = base + j * stride;
      const Region give = parts[static_cast<size_t>(j)];
      if (!give.empty()) round.sends.push_back({peer, give});
      if (!keep.empty()) round.receives.push_back({peer, keep, ReceiveMode::Combine});
    }
    schedule.rounds.push_back(std::move(round));
    current = keep;
    stride *= radix;
  }
  schedule.final_region = current;
  return schedule;
}

}  // namespace vki::composite::schedules
