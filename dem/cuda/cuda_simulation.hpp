// The DEM simulation on one CUDA device: the same step as dem::Simulation (cell list, forces with
// tangential spring history, walls, gas jets, semi-implicit Euler) running the same per-particle
// functions as kernels, with the particle state in device memory as structure-of-arrays:
//   dem::SingleRankDomain domain;               // or dem::MpiDomain domain(MPI_COMM_WORLD);
//   dem::CudaSimulation sim(config, domain);
//   sim.advance(100);                           // one rank: enqueued on sim.stream(), no sync
//   sim.write_render_particles(xyzr, speed, origin, render_stream);  // device to device
// On several ranks (one slab each, as dem::Simulation) every step first migrates particles and
// exchanges halos through the host (dem/cuda/slab_exchange.hpp): collective, and it waits for
// the stream. Each particle's contacts are summed in the CPU's order (cell by cell, ascending id
// within a cell), so results match the CPU backend, on any rank count, up to the last bits of
// the device's sin/exp (gas).
// This header carries no CUDA types: a stream is a CUstream_st* (what cudaStream_t points to).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dem/config.hpp"
#include "dem/domain.hpp"
#include "dem/initial_condition.hpp"
#include "dem/particle_state.hpp"

struct CUstream_st;

namespace vki::dem {

class CudaSimulation {
 public:
  // The default scene: config.particle_count particles on a jittered lattice.
  CudaSimulation(const DemConfig& config, Domain& domain);
  // Given particles, checked as dem::Simulation checks them; particle k gets global id k.
  CudaSimulation(const DemConfig& config, Domain& domain,
                 const std::vector<InitialParticle>& particles);
  ~CudaSimulation();
  CudaSimulation(const CudaSimulation&) = delete;
  CudaSimulation& operator=(const CudaSimulation&) = delete;

  void step();  // collective on several ranks
  void advance(uint64_t steps);

  double time() const { return time_; }
  uint64_t step_count() const { return steps_; }
  const DemConfig& config() const { return config_; }
  const DerivedParameters& parameters() const { return derived_; }
  std::size_t local_count() const { return count_; }  // owned by this rank
  // Particles this rank handed to a neighbour so far.
  uint64_t migrated_count() const { return migrated_; }
  // Wall time of this rank's migrations and halo exchanges so far, ms (0 on one rank): from the
  // step's stream drained to the arrivals and ghosts enqueued.
  double exchange_ms() const { return exchange_ms_; }
  uint64_t global_count();  // collective
  // The stream every step is enqueued on; synchronize() waits for it.
  CUstream_st* stream() const;
  void synchronize() const;
  std::size_t device_bytes() const;  // of the state, cell list and sort scratch

  // Writes the local_count() owned particles (in id order on one rank) into caller-owned device
  // memory on the caller's stream: xyzr gets 4 floats per particle (x, y, z relative to origin,
  // radius; 16-byte aligned), speed (if not null) |v| per particle. Ordered after the steps
  // enqueued so far and before any later one, without blocking the host.
  void write_render_particles(float* xyzr, float* speed, const std::array<double, 3>& origin,
                              CUstream_st* stream);

  // For tests: how many cell-list entries follow a larger id in their cell, as the last step
  // built the list (0 when each cell lists its particles by id, as on the CPU). Waits.
  std::size_t cell_entries_out_of_id_order() const;

  // The whole state, owned particles then the last step's ghosts, copied to the host (waits
  // for the steps enqueued so far); for tests.
  ParticleState download() const;

 private:
  struct Device;

  DemConfig config_;
  DerivedParameters derived_;
  Domain& domain_;
  std::size_t count_ = 0, ghosts_ = 0;
  double time_ = 0.0, exchange_ms_ = 0.0;
  uint64_t steps_ = 0, migrated_ = 0;
  std::unique_ptr<Device> device_;
};

// Name of the current CUDA device, or an Error when there is none.
std::string cuda_device_name();

}  // namespace vki::dem
