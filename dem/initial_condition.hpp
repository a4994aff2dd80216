// Initial particles: the default scene's jittered lattice in the lower part of the box, filled
// layer by layer from the floor, with radii and jitter drawn from the seed (the same on every
// machine: splitmix64, no library distributions).
#pragma once

#include <vector>

#include "dem/config.hpp"

namespace vki::dem {

struct InitialParticle {
  double x, y, z, vx, vy, vz, radius;
};

// config.particle_count particles at rest; UsageError when they do not fit in the box.
std::vector<InitialParticle> jittered_lattice(const DemConfig& config);

}  // namespace vki::dem
