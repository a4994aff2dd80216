// The CUDA backend's particles in device memory, structure-of-arrays as in ParticleState: owned
// particles first, then ghosts, in room for capacity() particles, so that a rank whose count
// changes with migration reallocates only when it outgrows the room (by half again).
#pragma once

#include <cuda_runtime.h>

#include <cstddef>
#include <cstdint>

#include "dem/cuda/device_array.hpp"
#include "dem/cuda/exchange_kernels.hpp"
#include "dem/particle_force.hpp"
#include "dem/particle_state.hpp"

namespace vki::dem {

class DeviceState {
 public:
  // Uploads start's owned particles (no ghosts), with room for `capacity` >= their count.
  DeviceState(const ParticleState& start, std::size_t capacity, cudaStream_t stream);

  std::size_t capacity() const { return id.size(); }
  // Makes room for `count` particles, keeping the first `owned` (state and spring history).
  void reserve(std::size_t count, std::size_t owned, cudaStream_t stream);

  ParticleArrays arrays() const;
  kernels::MutableParticles mutable_particles() const;
  std::size_t bytes() const;
  // Particles [0, count) with their forces and history, `owned` of them owned; waits for stream.
  ParticleState download(std::size_t count, std::size_t owned, cudaStream_t stream) const;

  DeviceArray<double> x, y, z, vx, vy, vz, wx, wy, wz, radius;
  DeviceArray<double> fx, fy, fz, tx, ty, tz;  // owned only
  DeviceArray<uint32_t> id;
  DeviceArray<uint32_t> partner;  // kMaxContacts per owned particle, as are the springs
  DeviceArray<double> spring_x, spring_y, spring_z;
};

}  // namespace vki::dem
