#include "dem/halo.hpp"

#include <vector>

#include "util/error.hpp"

namespace vki::dem {
namespace {

// Both neighbours' messages arrive concatenated; a message is whole records.
void check_records(const std::vector<double>& received, std::size_t record, const char* what) {
  VKI_REQUIRE(received.size() % record == 0, Error,
              "dem: a " << what << " message of " << received.size()
                        << " values is not whole records of " << record);
}

}  // namespace

std::size_t migrate(ParticleState& state, const Slab& slab, Domain& domain) {
  state.drop_ghosts();
  std::vector<double> to_lower, to_upper;
  std::vector<char> leaving(state.local_count, 0);
  std::size_t left = 0;
  for (std::size_t i = 0; i < state.local_count; ++i) {
    if (state.x[i] < slab.lo) {
      state.pack_migrant(i, to_lower);
    } else if (state.x[i] >= slab.hi) {
      state.pack_migrant(i, to_upper);
    } else {
      continue;
    }
    leaving[i] = 1;
    ++left;
  }
  if (left > 0) state.remove_locals(leaving);
  const std::vector<double> arrived = domain.exchange_with_neighbours(to_lower, to_upper);
  check_records(arrived, ParticleState::kMigrantRecord, "migration");
  for (std::size_t r = 0; r < arrived.size(); r += ParticleState::kMigrantRecord) {
    state.unpack_migrant(arrived.data() + r);
  }
  return left;
}

void exchange_halo(ParticleState& state, const Slab& slab, double width, Domain& domain) {
  std::vector<double> to_lower, to_upper;
  for (std::size_t i = 0; i < state.local_count; ++i) {
    if (state.x[i] < slab.lo + width) state.pack_ghost(i, to_lower);
    if (state.x[i] >= slab.hi - width) state.pack_ghost(i, to_upper);
  }
  const std::vector<double> ghosts = domain.exchange_with_neighbours(to_lower, to_upper);
  check_records(ghosts, ParticleState::kGhostRecord, "halo");
  for (std::size_t r = 0; r < ghosts.size(); r += ParticleState::kGhostRecord) {
    state.unpack_ghost(ghosts.data() + r);
  }
}

}  // namespace vki::dem
