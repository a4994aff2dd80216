// The simulation's particles as vkinsitu reads them: a vki_particle_arrays description (pointer,
// stride and type per component; float32 or float64; AoS or SoA) checked once at attach and read
// into the renderer's double-precision Particles at every rendered step.
//
// Memory kinds: host arrays are read here. CUDA device arrays are checked here alike (type,
// stride, NULL) and gathered on the GPU by insitu/cuda_particles.hpp; a build without CUDA
// refuses them (VKI_ERROR_UNSUPPORTED).
#pragma once

#include <cstddef>
#include <cstring>
#include <vector>

#include "io/particles.hpp"
#include "vkinsitu/vkinsitu.h"

namespace vki::insitu {

// An enum member of the caller's struct, read as the int a C caller may have stored.
template <class Enum>
int raw_enum(const Enum& field) {
  static_assert(sizeof(Enum) == sizeof(int));
  int value = 0;
  std::memcpy(&value, &field, sizeof value);
  return value;
}

// Throws ApiError unless vki_allocate_particles' arguments name a valid request (count 1 ..
// 2^32 - 1, known enums; VKI_MEMORY_CUDA: UNSUPPORTED in a build without CUDA).
void check_allocation(uint64_t count, int type, int layout, int memory);

// Throws ApiError (VKI_ERROR_INVALID_ARGUMENT naming the field, or VKI_ERROR_UNSUPPORTED) unless
// `arrays` describes readable particles.
void check_arrays(const vki_particle_arrays& arrays);

// Reads checked arrays into `out` (its storage is reused from frame to frame).
void read_particles(const vki_particle_arrays& arrays, Particles& out);

// Particle buffers vkinsitu owns (vki_allocate_particles): the pointers the simulation writes,
// and the arrays description visualize reads them through.
class ParticleBuffers {
 public:
  // Host memory; the arguments as check_allocation() accepts them.
  ParticleBuffers(uint64_t count, int type, int layout, int memory, bool with_scalar);
  const vki_particle_buffers& pointers() const { return pointers_; }
  const vki_particle_arrays& arrays() const { return arrays_; }

 private:
  std::vector<double> storage_;  // doubles: aligned for either element type
  vki_particle_buffers pointers_{};
  vki_particle_arrays arrays_{};
};

}  // namespace vki::insitu
