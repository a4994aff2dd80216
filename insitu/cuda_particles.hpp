// Particles in CUDA device memory for the in situ API (CUDA builds only): one set of Vulkan
// buffers exported to CUDA (cuda::SharedParticles, float32: float4 x, y, z, radius and one float
// scalar per particle) that the rasterizer renders in place.
//   Zero copy: vki_allocate_particles(VKI_MEMORY_CUDA) hands out device pointers into them.
//   Copy-in:   vki_attach_particles(VKI_MEMORY_CUDA) arrays of any supported type, layout and
//              stride are gathered into them by one kernel at every rendered step.
// Ordering: wait_for_writes() synchronizes the CUDA device, so whatever the simulation enqueued
// before vki_visualize is in the buffers; visualize is synchronous, so the simulation must not
// write them while it runs. Bounds and scalar range are reduced on the GPU; nothing but a few
// bytes of summary reaches the host. This header carries no CUDA types.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <utility>

#include "composite/scene_summary.hpp"
#include "render/compute_rasterizer.hpp"
#include "vkinsitu/vkinsitu.h"

namespace vki::cuda {
class SharedParticles;
}

namespace vki::insitu {

// Throws ApiError (VKI_ERROR_INVALID_ARGUMENT) unless every array of `checked` (already through
// check_arrays) lies in CUDA device or managed memory, first element to last.
void check_cuda_arrays(const vki_particle_arrays& checked);

class CudaParticles {
 public:
  // Throws ApiError: VKI_ERROR_UNSUPPORTED when no CUDA device is present or the session's
  // Vulkan device is not the current CUDA device (they must share memory).
  CudaParticles(vk::Context& context, uint64_t capacity, bool scalar);
  ~CudaParticles();
  CudaParticles(const CudaParticles&) = delete;
  CudaParticles& operator=(const CudaParticles&) = delete;

  uint64_t capacity() const;
  bool has_scalar() const;
  // Zero copy: x/y/z/radius interleaved (stride 16 bytes), scalar packed floats (stride 4).
  vki_particle_buffers pointers() const;

  // Waits until the CUDA device has finished everything enqueued so far, on every stream: the
  // simulation's writes of this step.
  void wait_for_writes() const;
  // Gathers `copy_in` (checked CUDA arrays of at most capacity() particles) if given, then
  // reduces the first `count` particles to this rank's summary.
  composite::LocalSummary prepare(const std::optional<vki_particle_arrays>& copy_in,
                                  uint64_t count);

  // Runs `render` between the acquire and release barriers of the shared buffers, with the
  // first `count` spheres as the rasterizer reads them.
  void render(uint64_t count, std::pair<double, double> scalar_range,
              const std::function<void(const SharedSpheres&)>& render) const;

  // The first `count` particles read back to the host, for frames the shared path cannot draw.
  Particles read(uint64_t count) const;

 private:
  vk::Context& context_;
  std::unique_ptr<cuda::SharedParticles> shared_;
  void* partial_ = nullptr;  // device memory of the reduction's per-block results
};

}  // namespace vki::insitu
