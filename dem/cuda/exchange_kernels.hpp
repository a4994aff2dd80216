// The device side of a multi-rank CUDA DEM step (dem/cuda/slab_exchange.hpp runs the host side):
// find the owned particles near a slab face, pack them as ParticleState's ghost records (and the
// spring history of those leaving) for the host's migrate() and exchange_halo(), then fill the
// holes the migrants leave and append what arrived (migrants with their history, ghosts
// without). Records are the flat layouts of ParticleState::pack_migrant / pack_ghost.
// Everything is enqueued on the given stream; nothing here synchronizes with the host.
#pragma once

#include <cuda_runtime.h>

#include <cstddef>
#include <cstdint>

#include "dem/particle_force.hpp"

namespace vki::dem::kernels {

// The whole of a particle, writable (ParticleArrays keeps radius and id read-only).
struct MutableParticles {
  ParticleArrays a;
  double* radius;
  uint32_t* id;
};

// Scratch bytes select_edge() needs for up to `capacity` owned particles.
std::size_t select_scratch_bytes(uint32_t capacity);
// selected[0 .. *selected_count) = the owned particles i < count, ascending, with
// x < lo + width or x >= hi - width: every particle that may leave the slab or be a neighbour's
// ghost. flag holds `count` bytes of scratch; *selected_count is device memory.
void select_edge(void* scratch, std::size_t scratch_bytes, uint32_t count, const double* x,
                 double lo, double hi, double width, uint8_t* flag, uint32_t* selected,
                 uint32_t* selected_count, cudaStream_t stream);

// records[k * kGhostRecord ..] = the ghost record of particle selected[k], k < count.
void pack_ghosts(uint32_t count, const uint32_t* selected, const ParticleArrays& a, double* records,
                 cudaStream_t stream);
// histories[k * kHistoryRecord ..] = the spring history of particle selected[k], k < count:
// kMaxContacts slots of (partner, spring x, y, z), a migrant record's tail.
inline constexpr std::size_t kHistoryRecord = 4 * kMaxContacts;
void pack_histories(uint32_t count, const uint32_t* selected, const ParticleArrays& a,
                    double* histories, cudaStream_t stream);

// For k < count: particle moves[2 k + 1] (its kinematics, id, forces' history) overwrites
// particle moves[2 k]. Sources and destinations must be disjoint.
void move_particles(uint32_t count, const uint32_t* moves, const MutableParticles& p,
                    cudaStream_t stream);

// Writes count records (kMigrantRecord values each with history, else kGhostRecord) into
// particles first, first + 1, ...
void unpack_particles(uint32_t count, const double* records, bool with_history, uint32_t first,
                      const MutableParticles& p, cudaStream_t stream);

}  // namespace vki::dem::kernels
