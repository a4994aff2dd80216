// Moving particles between slabs: migration hands owned particles that left this rank's slab
// (with their spring history) to the neighbour that now owns them; the halo exchange appends
// ghost copies of the neighbours' particles within one cell of this slab, all a force sum needs.
// Particles move less than a cell per step, so only neighbours ever talk.
#pragma once

#include <cstddef>

#include "dem/domain.hpp"
#include "dem/particle_state.hpp"

namespace vki::dem {

// Drops any ghosts, then migrates; returns how many particles left this rank. Collective.
std::size_t migrate(ParticleState& state, const Slab& slab, Domain& domain);

// Appends the neighbours' particles within `width` of the slab as ghosts. Collective.
void exchange_halo(ParticleState& state, const Slab& slab, double width, Domain& domain);

}  // namespace vki::dem
