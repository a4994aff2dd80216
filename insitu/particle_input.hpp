// The simulation's particles as vkinsitu reads them: a vki_particle_arrays description (pointer,
// stride and type per component; float32 or float64; AoS or SoA) checked once at attach and read
// into the renderer's double-precision Particles at every rendered step.
//
// Memory kinds: host arrays are read here. CUDA device arrays are the seam where cuda_interop/
// plugs in (a device-to-device copy into the shared buffer, DESIGN.md "Share"); until it does,
// they are VKI_ERROR_UNSUPPORTED with a message saying so.
#pragma once

#include <cstddef>
#include <vector>

#include "io/particles.hpp"
#include "vkinsitu/vkinsitu.h"

namespace vki::insitu {

// Throws ApiError (VKI_ERROR_INVALID_ARGUMENT naming the field, or VKI_ERROR_UNSUPPORTED) unless
// `arrays` describes readable particles.
void check_arrays(const vki_particle_arrays& arrays);

// Reads checked arrays into `out` (its storage is reused from frame to frame).
void read_particles(const vki_particle_arrays& arrays, Particles& out);

// Particle buffers vkinsitu owns (vki_allocate_particles): the pointers the simulation writes,
// and the arrays description visualize reads them through.
class ParticleBuffers {
 public:
  // Throws ApiError: INVALID_ARGUMENT for count 0 or a bad enum, UNSUPPORTED for CUDA memory.
  ParticleBuffers(uint64_t count, int type, int layout, int memory, bool with_scalar);
  const vki_particle_buffers& pointers() const { return pointers_; }
  const vki_particle_arrays& arrays() const { return arrays_; }

 private:
  std::vector<double> storage_;  // doubles: aligned for either element type
  vki_particle_buffers pointers_{};
  vki_particle_arrays arrays_{};
};

}  // namespace vki::insitu
