// The CPU backend: runs the per-particle kernels of particle_force.hpp over the owned particles,
// the range split into one contiguous block per std::thread. Forces complete on all threads
// before any particle moves, since force sums read the neighbours' positions.
#pragma once

#include "dem/cell_list.hpp"
#include "dem/particle_force.hpp"
#include "dem/particle_state.hpp"

namespace vki::dem {

ParticleArrays arrays_of(ParticleState& state);

class CpuBackend {
 public:
  explicit CpuBackend(unsigned threads);
  unsigned threads() const { return threads_; }
  void compute_forces(const StepParameters& p, ParticleState& state, const CellList& cells) const;
  void integrate(double density, double dt, ParticleState& state) const;

 private:
  unsigned threads_;
};

}  // namespace vki::dem
