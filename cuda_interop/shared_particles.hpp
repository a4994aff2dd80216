// Particle buffers a CUDA simulation writes in place and Vulkan renders from: allocated by
// Vulkan with export (MemoryIntent::Exportable) and imported into CUDA, so nothing is copied.
// Layout: `capacity` positions of four values (x, y, z, radius; float32 like CUDA's float4, or
// float64 like double4) and, optionally, one scalar per particle of the same precision.
//
// Ownership: this object owns the Vulkan buffers and their CUDA imports; the device pointers it
// hands out are valid for its lifetime and must not be freed by the simulation. Destruction
// unmaps the CUDA side before Vulkan frees the memory. The simulation must have finished using
// the pointers (its stream synchronized, or the handoff's last step released) before that.
//
// A simulation that keeps its own cudaMalloc arrays calls copy_in() instead: one device-to-device
// copy per array on its stream, timed with CUDA events (last_copy_ms()).
#pragma once

#include <cstdint>
#include <memory>

#include "cuda_interop/external_memory.hpp"
#include "cuda_interop/external_timeline.hpp"
#include "io/particles.hpp"
#include "vk/buffer.hpp"

namespace vki::vk {
class Context;
}

namespace vki::cuda {

enum class Precision { Float32, Float64 };

struct SharedParticlesLayout {
  uint64_t capacity = 0;
  Precision precision = Precision::Float32;
  bool scalar = false;
};

class SharedParticles {
 public:
  SharedParticles(vk::Context& context, const SharedParticlesLayout& layout);
  ~SharedParticles();
  SharedParticles(const SharedParticles&) = delete;
  SharedParticles& operator=(const SharedParticles&) = delete;

  const SharedParticlesLayout& layout() const { return layout_; }
  uint64_t value_bytes() const { return layout_.precision == Precision::Float32 ? 4 : 8; }

  // CUDA device pointers for the simulation; scalars() is null without a scalar.
  void* positions() const { return positions_cuda_->data(); }
  void* scalars() const { return scalars_cuda_ ? scalars_cuda_->data() : nullptr; }
  // Typed: positions_as<float4>() or positions_as<double4>(); the size must match the layout.
  template <class Vec4>
  Vec4* positions_as() const {
    require_element_bytes(sizeof(Vec4), 4);
    return static_cast<Vec4*>(positions());
  }
  template <class Value>
  Value* scalars_as() const {
    require_element_bytes(sizeof(Value), 1);
    return static_cast<Value*>(scalars());
  }

  // The Vulkan side: the buffers, and the ownership barriers around every use of them.
  const vk::Buffer& positions_buffer() const { return positions_; }
  const vk::Buffer* scalars_buffer() const { return layout_.scalar ? &scalars_ : nullptr; }
  void acquire(VkCommandBuffer cb) const;
  void release(VkCommandBuffer cb) const;

  // Copy-in path: `count` particles from the simulation's own device arrays (same layout and
  // precision; `scalars` may be null when the layout has none) into the shared buffers, enqueued
  // on `stream`.
  void copy_in(Stream stream, const void* positions, const void* scalars, uint64_t count);
  // GPU time of the last copy_in in ms (waits for that copy to finish); 0 before any.
  double last_copy_ms() const;

  // The first `count` particles as the host renderer takes them, read through Vulkan (acquire,
  // copy, release): the bridge until the rasterizer renders straight from the shared buffers.
  Particles read_particles(uint64_t count) const;

 private:
  void require_element_bytes(uint64_t bytes, uint64_t values) const;

  vk::Context& context_;
  SharedParticlesLayout layout_;
  vk::Buffer positions_, scalars_;
  // Declared after the buffers they import, so they are destroyed first.
  std::unique_ptr<CudaExternalBuffer> positions_cuda_, scalars_cuda_;
  struct CopyTimer;
  std::unique_ptr<CopyTimer> timer_;
};

}  // namespace vki::cuda
