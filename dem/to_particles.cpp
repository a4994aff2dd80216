#include "dem/to_particles.hpp"

#include <cmath>

namespace vki::dem {

Particles to_particles(const Simulation& simulation) {
  const ParticleState& s = simulation.state();
  Particles out;
  out.source = "dem";
  out.spheres.reserve(s.local_count);
  out.scalar.reserve(s.local_count);
  out.global_index.reserve(s.local_count);
  for (std::size_t i = 0; i < s.local_count; ++i) {
    out.spheres.push_back({s.x[i], s.y[i], s.z[i], s.radius[i]});
    out.scalar.push_back(std::sqrt(s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] + s.vz[i] * s.vz[i]));
    out.global_index.push_back(s.id[i]);
  }
  return out;
}

}  // namespace vki::dem
