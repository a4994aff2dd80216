// This rank's owned DEM particles as the renderer's Particles: spheres, speed as the colour
// scalar, and global ids as global_index, so ID images do not depend on the decomposition.
#pragma once

#include "dem/simulation.hpp"
#include "io/particles.hpp"

namespace vki::dem {

Particles to_particles(const Simulation& simulation);

}  // namespace vki::dem
