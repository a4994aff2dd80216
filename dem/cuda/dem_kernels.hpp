// The launches of one CUDA DEM step, each a thin kernel over the shared per-particle functions of
// dem/particle_force.hpp and dem/cell_list.hpp (the CPU backend runs the same functions), plus
// the CUB radix sort that builds the cell list and the export of positions for the renderer.
// Everything is enqueued on the given stream; nothing here synchronizes with the host.
#pragma once

#include <cuda_runtime.h>

#include <cstddef>
#include <cstdint>

#include "dem/cell_list.hpp"
#include "dem/particle_force.hpp"

namespace vki::dem::kernels {

// key[i] = (window cell of particle i, as CellList::build() computes it) << id_bits | id[i];
// every id must be below 2^id_bits.
void compute_cell_keys(uint32_t count, const double* x, const double* y, const double* z,
                       const uint32_t* id, const CellView& cells, int id_bits, uint64_t* key,
                       cudaStream_t stream);

// Scratch bytes sort_by_cell() needs for `count` particles and key bits [begin_bit, end_bit).
std::size_t sort_scratch_bytes(uint32_t count, int begin_bit, int end_bit);
// Stable radix sort of (key, order) into (sorted_key, entries) on key bits [begin_bit, end_bit):
// with order = 0, 1, 2, ... each cell lists its particles in ascending id, as on the CPU, when
// the bits cover the ids, or when they cover the cell only and index order is id order.
void sort_by_cell(void* scratch, std::size_t scratch_bytes, const uint64_t* key,
                  uint64_t* sorted_key, const uint32_t* order, uint32_t* entries, uint32_t count,
                  int begin_bit, int end_bit, cudaStream_t stream);
// start[c] = the first entry of cell c, for c in [0, cell_count]; start[cell_count] = count.
void find_cell_starts(const uint64_t* sorted_key, int id_bits, uint32_t count, uint32_t cell_count,
                      uint32_t* start, cudaStream_t stream);

// particle_force() for particles [0, count): forces, torques and spring history.
void compute_forces(uint32_t count, const StepParameters& p, const ParticleArrays& a,
                    const CellView& cells, cudaStream_t stream);
// integrate_particle() for particles [0, count).
void integrate(uint32_t count, double density, double dt, const ParticleArrays& a,
               cudaStream_t stream);

// xyzr[4 i ..] = (x - origin, y - origin, z - origin, radius) in float32 (16-byte aligned), and
// speed[i] = |v| unless speed is null.
void write_render_particles(uint32_t count, const ParticleArrays& a, const double origin[3],
                            float* xyzr, float* speed, cudaStream_t stream);

}  // namespace vki::dem::kernels
