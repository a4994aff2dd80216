// Test input shared by the DEM suites: the default lattice given deterministic pseudo-random
// velocities (a fixed LCG, so every rank and run draws the same), to make particles collide
// and cross slab boundaries from the first step.
#pragma once

#include <cstdint>
#include <vector>

#include "dem/initial_condition.hpp"

namespace vki::dem {

inline std::vector<InitialParticle> agitated_lattice(const DemConfig& c, double speed,
                                                     uint64_t seed) {
  std::vector<InitialParticle> particles = jittered_lattice(c);
  uint64_t state = seed;
  auto next = [&] {  // uniform in [-1, 1)
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) * 0x1.0p-53 * 2.0 - 1.0;
  };
  for (InitialParticle& q : particles) {
    q.vx = speed * next();
    q.vy = speed * next();
    q.vz = speed * next();
  }
  return particles;
}

}  // namespace vki::dem
