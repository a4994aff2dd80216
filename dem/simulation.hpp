// A soft-sphere DEM simulation on one rank's slab of the box:
//   dem::SingleRankDomain domain;            // or dem::MpiDomain domain(MPI_COMM_WORLD);
//   dem::Simulation sim(config, domain, threads);
//   sim.advance(100);                        // collective when the domain has several ranks
//   sim.state().x[i] for i < sim.local_count(), sim.kinetic_energy() (global, collective)
// A step: migrate particles that left the slab, exchange halos, rebuild the cell list, compute
// forces (CPU backend, threaded), integrate. The trajectory of every particle is independent of
// the rank count and the thread count, bit for bit (see dem/cell_list.hpp for why).
#pragma once

#include <cstdint>
#include <vector>

#include "dem/cell_list.hpp"
#include "dem/config.hpp"
#include "dem/cpu_backend.hpp"
#include "dem/domain.hpp"
#include "dem/initial_condition.hpp"
#include "dem/particle_state.hpp"

namespace vki::dem {

class Simulation {
 public:
  // The default scene: config.particle_count particles on a jittered lattice.
  Simulation(const DemConfig& config, Domain& domain, unsigned threads);
  // Given particles, the same list on every rank (each keeps those in its slab); particle k gets
  // global id k. Radii must lie within the config's radius range, centres inside the box.
  Simulation(const DemConfig& config, Domain& domain, unsigned threads,
             const std::vector<InitialParticle>& particles);

  void step();  // collective
  void advance(uint64_t steps);

  double time() const { return time_; }
  uint64_t step_count() const { return steps_; }
  const DemConfig& config() const { return config_; }
  const DerivedParameters& parameters() const { return derived_; }
  const Slab& slab() const { return slab_; }

  std::size_t local_count() const { return state_.local_count; }
  // Owned particles first (local_count of them), then the last step's ghosts.
  const ParticleState& state() const { return state_; }
  // Particles this rank handed to a neighbour so far.
  uint64_t migrated_count() const { return migrated_; }
  // Wall time of this rank's migrations and halo exchanges so far, ms.
  double exchange_ms() const { return exchange_ms_; }

  uint64_t global_count();  // collective
  double kinetic_energy();  // translational + rotational, all ranks; collective

  // What the force kernel gets for the current state (shared with the CUDA backend).
  StepParameters step_parameters() const;

 private:
  DemConfig config_;
  DerivedParameters derived_;
  Domain& domain_;
  Slab slab_;
  CpuBackend backend_;
  CellList cells_;
  ParticleState state_;
  double time_ = 0.0, exchange_ms_ = 0.0;
  uint64_t steps_ = 0, migrated_ = 0;
};

}  // namespace vki::dem
